#pragma once
/// The config options `tessera render` and `tessera submit` share: --config
/// FILE (a JSON object of config keys) and --set KEY=JSON (repeatable,
/// applied in order over the file). One parser, so a config that renders
/// locally is the config a server is sent.
#include "render/render_config.h"
#include "tools/cli_args.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tessera::cli {

/// The help lines of these options, for each command's --help.
inline constexpr const char* kConfigFlagsHelp =
    "  --config FILE         a JSON object of config keys (see README)\n"
    "  --set KEY=JSON        override one config key, e.g. --set spp=[4,4]\n"
    "                        --set sampler=independent (repeatable, applied in order)\n";

class ConfigFlags {
 public:
  /// Takes the cursor's current option (and its value) if it is one of
  /// these; false when it is not.
  bool take(ArgCursor& args);
  [[nodiscard]] bool empty() const { return file_.empty() && sets_.empty(); }
  /// The effective config: the defaults, the file, each --set; validated.
  [[nodiscard]] RenderConfig config() const;
  /// Only the keys given, as one JSON object, validated as config() is: what
  /// a server applies over its own defaults (which may differ from ours, e.g.
  /// the accel layout its CPU prefers).
  [[nodiscard]] nlohmann::json given() const;

 private:
  std::string file_;
  std::vector<std::string> sets_;
};

}  // namespace tessera::cli

#include "tools/config_flags.h"

namespace tessera::cli {

bool ConfigFlags::take(ArgCursor& args) {
  if (args.arg() == "--config") file_ = args.value();
  else if (args.arg() == "--set") sets_.push_back(args.value());
  else return false;
  return true;
}

RenderConfig ConfigFlags::config() const { return load_config(file_, sets_); }

nlohmann::json ConfigFlags::given() const {
  (void)config();  // the same errors, in the same order, as a local render
  nlohmann::json out = file_.empty() ? nlohmann::json::object() : read_config_file(file_);
  for (const std::string& s : sets_) {
    auto [key, value] = parse_set(s);
    out[key] = std::move(value);
  }
  return out;
}

}  // namespace tessera::cli

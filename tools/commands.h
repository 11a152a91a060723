#pragma once
/// Every `tessera` subcommand, once: its name, what it does, and which
/// executable runs it. `tessera` runs the product commands and hands the lab
/// commands to `tessera-lab` beside it, so the render and serve path links
/// neither the benchmarks nor the studies; both print help from this table.
#include <array>
#include <string_view>

namespace tessera::cli {

enum class Binary { Product, Lab };

struct CommandInfo {
  std::string_view name;
  std::string_view summary;
  Binary binary;
};

inline constexpr std::array<CommandInfo, 8> kCommands = {{
    {"render", "render one scene to an EXR        (tessera render --help)", Binary::Product},
    {"serve", "the HTTP render service           (tessera serve --help)", Binary::Product},
    {"submit", "send a render to a server         (tessera submit --help)", Binary::Product},
    {"jobs", "list a server's jobs              (tessera jobs --help)", Binary::Product},
    {"converge", "error against time per sampler    (tessera converge --help)", Binary::Lab},
    {"scale", "thread scaling and its projection (tessera scale --help)", Binary::Lab},
    {"bench", "benchmarks: traverse, build, render, tlas-model, sampler (tessera bench --help)", Binary::Lab},
    {"stability", "run the numerical-stability cases (tessera stability --help)", Binary::Lab},
}};

[[nodiscard]] constexpr const CommandInfo* find_command(std::string_view name) {
  for (const CommandInfo& c : kCommands)
    if (c.name == name) return &c;
  return nullptr;
}

/// Name of the executable that runs the lab commands, beside `tessera`.
inline constexpr std::string_view kLabExecutable = "tessera-lab";

}  // namespace tessera::cli

#pragma once
/// The part of main() both executables share: help from the command table,
/// dispatch by name, and one line per error with the documented exit code
/// (2 for usage and input errors, 1 for everything else).
#include "tools/commands.h"

#include <functional>
#include <string_view>

namespace tessera::cli {

using CommandFn = int (*)(int argc, char** argv);

/// Runs argv[1] through `dispatch`, which returns the command's function
/// or null when this executable does not run it (`fallback` is then called
/// with the command; it must not return on success).
int run_main(int argc, char** argv, const std::function<CommandFn(std::string_view)>& dispatch,
             const std::function<int(const CommandInfo&, int, char**)>& fallback);

}  // namespace tessera::cli

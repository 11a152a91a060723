#pragma once
/// The argument loop every `tessera` subcommand shares: walk the arguments in
/// order, take an option's value, and end with the same usage errors, so all
/// commands word them alike ("--x needs a value", "unknown option '--x' (see
/// tessera COMMAND --help)", "unexpected argument 'x'").
#include "tools/cli_common.h"

#include <string>

namespace tessera::cli {

class ArgCursor {
 public:
  /// `command` names the subcommand in the errors ("render", "bench sampler").
  ArgCursor(int argc, char** argv, std::string command, int first = 0)
      : argc_(argc), argv_(argv), command_(std::move(command)), i_(first - 1) {}

  /// Moves to the next argument; false once they are all read.
  bool next() {
    if (++i_ >= argc_) return false;
    arg_ = argv_[i_];
    return true;
  }
  [[nodiscard]] const std::string& arg() const { return arg_; }
  [[nodiscard]] bool help() const { return arg_ == "-h" || arg_ == "--help"; }

  /// The value that follows the current option.
  std::string value() {
    if (i_ + 1 >= argc_) throw UsageError(arg_ + " needs a value");
    return argv_[++i_];
  }

  /// The current argument is not an option the command knows: the error for
  /// an option, else it fills `slot` (the one positional argument) once.
  /// `extra` is appended to the "unexpected argument" error.
  void positional(std::string& slot, const std::string& extra = "") const {
    if (!arg_.empty() && arg_[0] == '-') unknown();
    if (!slot.empty()) throw UsageError("unexpected argument '" + arg_ + "'" + extra);
    slot = arg_;
  }
  /// A command without positional arguments: every leftover is an error.
  [[noreturn]] void unknown() const {
    if (!arg_.empty() && arg_[0] == '-')
      throw UsageError("unknown option '" + arg_ + "' (see tessera " + command_ + " --help)");
    throw UsageError("unexpected argument '" + arg_ + "' (see tessera " + command_ + " --help)");
  }

 private:
  int argc_;
  char** argv_;
  std::string command_;
  int i_;
  std::string arg_;
};

}  // namespace tessera::cli

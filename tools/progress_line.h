#pragma once
/// Progress for people on stdout: on a terminal one line redrawn in place
/// ("\r"), otherwise a plain line whenever the state changes or another
/// tenth of the work is done, so a log or a pipe gets a short record.
#include <cstdio>
#include <string>

namespace tessera::cli {

class ProgressLine {
 public:
  ProgressLine(std::FILE* out, bool terminal) : out_(out), terminal_(terminal) {}
  /// `what` names the job or batch; `detail` follows the percentage.
  void show(const std::string& what, const std::string& state, double progress, const std::string& detail = "");
  /// Ends a redrawn line, so what follows starts on its own.
  void end();

 private:
  std::FILE* out_;
  bool terminal_;
  bool drawn_ = false;
  size_t last_width_ = 0;
  std::string last_state_;
  int last_tenth_ = -1;
};

/// "[#####     ]" for `progress` in [0, 1].
[[nodiscard]] std::string progress_bar(double progress, int width = 24);

}  // namespace tessera::cli

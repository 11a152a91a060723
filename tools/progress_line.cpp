#include "tools/progress_line.h"

#include <algorithm>
#include <cmath>

namespace tessera::cli {

std::string progress_bar(double progress, int width) {
  const double p = std::clamp(std::isfinite(progress) ? progress : 0.0, 0.0, 1.0);
  const size_t fill = size_t(std::floor(p * width));
  std::string bar(size_t(width) + 2, ' ');
  bar.front() = '[';
  bar.back() = ']';
  std::fill_n(bar.begin() + 1, fill, '#');
  return bar;
}

void ProgressLine::show(const std::string& what, const std::string& state, double progress, const std::string& detail) {
  const int percent = int(std::floor(std::clamp(progress, 0.0, 1.0) * 100.0));
  std::string line = what + "  " + state + "  " + progress_bar(progress) + " " + std::to_string(percent) + "%";
  if (!detail.empty()) line += "  " + detail;
  if (terminal_) {
    // Blanks over the rest of a longer previous line.
    const size_t width = line.size();
    if (width < last_width_) line += std::string(last_width_ - width, ' ');
    last_width_ = width;
    std::fprintf(out_, "\r%s", line.c_str());
    drawn_ = true;
  } else {
    const int tenth = percent / 10;
    if (state == last_state_ && tenth == last_tenth_) return;
    last_state_ = state;
    last_tenth_ = tenth;
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

void ProgressLine::end() {
  if (drawn_) std::fprintf(out_, "\n");
  drawn_ = false;
  last_width_ = 0;
}

}  // namespace tessera::cli

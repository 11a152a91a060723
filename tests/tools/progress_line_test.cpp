// The progress line: redrawn in place on a terminal, a short record of plain
// lines otherwise.
#include "tools/progress_line.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace tessera::cli {
namespace {

/// Everything `draw` writes to a ProgressLine.
template <class Fn>
std::string written(bool terminal, Fn draw) {
  std::FILE* f = std::tmpfile();
  {
    ProgressLine line(f, terminal);
    draw(line);
  }
  std::rewind(f);
  std::string out;
  for (int c; (c = std::fgetc(f)) != EOF;) out += char(c);
  std::fclose(f);
  return out;
}

TEST(ProgressLine, OnATerminalOneLineIsRedrawn) {
  const std::string out = written(true, [](ProgressLine& l) {
    l.show("j1", "running", 0.5, "12.0 s");
    l.show("j1", "done", 1.0);
    l.end();
  });
  const std::string first = "j1  running  [############            ] 50%  12.0 s";
  const std::string second = "j1  done  [########################] 100%";
  // The shorter second line blanks out what is left of the first.
  EXPECT_EQ(out, "\r" + first + "\r" + second + std::string(first.size() - second.size(), ' ') + "\n");
}

TEST(ProgressLine, OffATerminalALineForEachStateAndTenth) {
  const std::string out = written(false, [](ProgressLine& l) {
    for (double p : {0.0, 0.0, 0.05, 0.12, 0.15, 0.31}) l.show("j1", "running", p);
    l.show("j1", "done", 1.0);
    l.end();
  });
  EXPECT_EQ(out,
            "j1  running  [                        ] 0%\n"
            "j1  running  [##                      ] 12%\n"
            "j1  running  [#######                 ] 31%\n"
            "j1  done  [########################] 100%\n");
}

}  // namespace
}  // namespace tessera::cli

// HDR-FLIP through tools/flip_metric.py, and the script runner under it.
// FLIP itself is optional (tools/bootstrap.sh flip): without it the value
// is empty and the note must say why; with it, FLIP must be 0 for equal
// images and grow with the error.
#include "scheduler/flip_metric.h"
#include "scheduler/script_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

namespace tessera {
namespace {

RgbImage gradient(int w, int h, float noise) {
  RgbImage img{w, h, std::vector<float>(size_t(w) * size_t(h) * 3)};
  for (size_t i = 0; i < img.rgb.size(); ++i) {
    const float wobble = noise * float(int((i * 2654435761u) % 17) - 8) / 8.0f;  // deterministic "noise"
    img.rgb[i] = std::max(0.0f, 0.2f + 0.6f * float(i % size_t(3 * w)) / float(3 * w) + wobble);
  }
  return img;
}

/// Whether the interpreter Tessera would use can import flip_evaluator.
bool flip_installed() {
  const std::string cmd = python_interpreter() + " -c 'import flip_evaluator' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

TEST(FlipMetric, ZeroForEqualImagesAndGrowsWithErrorOrSaysWhyNot) {
  const RgbImage ref = gradient(48, 32, 0.0f);
  const FlipResult same = hdr_flip(ref, ref);
  if (!flip_installed()) {
    // Without the optional module the value is absent and the note says how to get it.
    EXPECT_FALSE(same.value.has_value());
    EXPECT_NE(same.note.find("tools/bootstrap.sh flip"), std::string::npos) << same.note;
    GTEST_SKIP() << "flip_evaluator is not importable by " << python_interpreter()
                 << " (tools/bootstrap.sh flip installs it); only the note was checked";
  }
  ASSERT_TRUE(same.value.has_value()) << same.note;
  EXPECT_NEAR(*same.value, 0.0, 1e-6);
  const FlipResult a = hdr_flip(gradient(48, 32, 0.05f), ref);
  const FlipResult b = hdr_flip(gradient(48, 32, 0.3f), ref);
  ASSERT_TRUE(a.value && b.value) << a.note << " / " << b.note;
  EXPECT_GT(*a.value, 0.0);
  EXPECT_GT(*b.value, *a.value);
  EXPECT_NE(a.note.find("flip-evaluator"), std::string::npos) << a.note;
}

TEST(FlipMetric, AnInterpreterWithoutTheModuleGivesANoteNotAValue) {
  // Debian's own python3 never has flip-evaluator (it is not packaged), so
  // this path runs on every machine, FLIP installed or not.
  ASSERT_EQ(setenv("TESSERA_PYTHON", "/usr/bin/python3", 1), 0);
  const bool debian_has_it = flip_installed();
  const FlipResult r = hdr_flip(gradient(8, 8, 0.0f), gradient(8, 8, 0.1f));
  unsetenv("TESSERA_PYTHON");
  if (debian_has_it) {
    EXPECT_TRUE(r.value.has_value()) << r.note;
  } else {
    EXPECT_FALSE(r.value.has_value());
    EXPECT_NE(r.note.find("flip_evaluator is not installed"), std::string::npos) << r.note;
  }
}

TEST(FlipMetric, SizeMismatchIsANoteNotAValue) {
  const FlipResult r = hdr_flip(gradient(4, 4, 0.0f), gradient(4, 5, 0.0f));
  EXPECT_FALSE(r.value.has_value());
  EXPECT_FALSE(r.note.empty());
}

TEST(ScriptRunner, LastLineSkipsTrailingBlankLines) {
  ScriptResult r;
  r.output = "first\nsecond\n\n";
  EXPECT_EQ(r.last_line(), "second");
  r.output = "only";
  EXPECT_EQ(r.last_line(), "only");
  r.output = "\n\n";
  EXPECT_EQ(r.last_line(), "");
}

TEST(ScriptRunner, AMissingScriptFailsWithoutThrowing) {
  const ScriptResult r = run_tool_script("no_such_script.py", {});
  EXPECT_FALSE(r.ok());
}

}  // namespace
}  // namespace tessera

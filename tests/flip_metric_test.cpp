// HDR-FLIP through tools/flip_metric.py, and the script runner under it.
// FLIP itself is optional (tools/bootstrap.sh flip): without it the value
// is empty and the note must say why; with it, FLIP must be 0 for equal
// images and grow with the error.
#include "flip_metric.h"
#include "script_runner.h"

#include <gtest/gtest.h>

#include <cmath>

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

TEST(FlipMetric, ZeroForEqualImagesAndGrowsWithError) {
  const RgbImage ref = gradient(48, 32, 0.0f);
  const FlipResult same = hdr_flip(ref, ref);
  if (!same.value) GTEST_SKIP() << same.note;
  EXPECT_NEAR(*same.value, 0.0, 1e-6);
  const FlipResult a = hdr_flip(gradient(48, 32, 0.05f), ref);
  const FlipResult b = hdr_flip(gradient(48, 32, 0.3f), ref);
  ASSERT_TRUE(a.value && b.value) << a.note << " / " << b.note;
  EXPECT_GT(*a.value, 0.0);
  EXPECT_GT(*b.value, *a.value);
  EXPECT_NE(a.note.find("flip-evaluator"), std::string::npos) << a.note;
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

// The glTF sample models under scenes/samples/ (real content: no lights, few
// cameras) render with no config at all into a lit, framed image: not black,
// the model covering a fair part of the frame, nothing non-finite.
#include "io/exr_io.h"
#include "io/gltf_loader.h"
#include "scheduler/render_scene.h"
#include "support/test_scenes.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace tessera {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> sample_models() {
  std::vector<std::string> out;
  for (const fs::directory_entry& d : fs::directory_iterator(test::source_path("scenes/samples"))) {
    if (!d.is_directory()) continue;
    for (const fs::directory_entry& f : fs::directory_iterator(d.path()))
      if (f.path().extension() == ".gltf" || f.path().extension() == ".glb") out.push_back(f.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(SampleModels, AtLeastSixAreBundled) { EXPECT_GE(sample_models().size(), 6u); }

class SampleModel : public ::testing::TestWithParam<std::string> {};

TEST_P(SampleModel, RendersLitAndFramedWithTheDefaults) {
  const Scene scene = load_gltf_file(GetParam());
  // The defaults, smaller: depth, camera and environment as a user gets them.
  RenderConfig cfg = RenderConfig::from_json(json::parse(R"({"width": 48, "height": 36, "spp": 2, "threads": 2,
                                                              "max_depth": 3, "aovs": ["depth"]})"));
  ArenaPool pool;
  const RenderResult r = render_scene(pool, scene, cfg);
  EXPECT_EQ(r.stats.counters.nonfinite_samples, 0u);
  for (const std::string& w : r.stats.warnings) EXPECT_EQ(w.find("the image is black"), std::string::npos) << w;
  // Covered pixels: those whose camera rays hit the model (the depth AOV counts hits).
  size_t covered = 0;
  double sum = 0.0;
  for (const ChannelPlane& p : r.film.extra_channels())
    if (p.name == "Z")
      for (float z : p.values) covered += z > 0.0f;
  for (const FilmPixel& p : r.film.pixels()) sum += p.mean(0) + p.mean(1) + p.mean(2);
  const double frac = double(covered) / double(r.film.pixels().size());
  EXPECT_GT(frac, 0.05) << "the model is (nearly) out of view";
  EXPECT_GT(sum / double(r.film.pixels().size()), 0.05) << "black";
}

INSTANTIATE_TEST_SUITE_P(Bundled, SampleModel, ::testing::ValuesIn(sample_models()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           return fs::path(i.param).stem().string();
                         });

}  // namespace
}  // namespace tessera

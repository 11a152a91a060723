// Adaptive sampling and budgets over HTTP: the same config keys as the CLI,
// the same image and per-pixel sample counts (EXR channel spp), and a 422
// naming the member for a bad adaptive object.
#include "support/server_fixture.h"
#include "io/exr_io.h"

#include <OpenImageIO/imageio.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace tessera::test {
namespace {

/// One channel of an EXR file, by name (empty when it has none).
std::vector<float> exr_channel(const std::string& path, const std::string& name) {
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  const OIIO::ImageSpec spec = in->spec();
  const int c = spec.channelindex(name);
  std::vector<float> v;
  if (c >= 0) {
    v.resize(size_t(spec.width) * size_t(spec.height));
    EXPECT_TRUE(in->read_image(0, 0, c, c + 1, OIIO::TypeDesc::FLOAT, v.data()));
  }
  in->close();
  return v;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + std::to_string(getpid()) + ".exr")).string();
}

TEST(ServerAdaptive, SameImageAndSampleCountsAsTheCli) {
  TestServer s;
  auto c = s.client();
  const nlohmann::json cfg = {{"width", 24}, {"height", 24}, {"spp", {2, 2}}, {"max_depth", 3}, {"threads", 2},
                              {"adaptive", {{"threshold", 0.1}, {"min_spp", 8}, {"max_spp", 128}}}};
  auto r = post_json(c, "/v1/render", render_body(named("cornell-bunny"), cfg));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const std::string served = temp_path("tessera_adaptive_served_");
  std::ofstream(served, std::ios::binary) << r->body;
  const nlohmann::json st = nlohmann::json::parse(r->get_header_value("X-Tessera-Stats"));
  EXPECT_EQ(st["stop_reason"], "converged");
  EXPECT_EQ(st["config"]["adaptive"]["threshold"], 0.1);

  const std::string cli = temp_path("tessera_adaptive_cli_");
  const std::string cmd = std::string(TESSERA_BINARY) + " render " + source_path("scenes/cornell-bunny.gltf") +
                          " -o " + cli + " --quiet --set width=24 --set height=24 --set spp=[2,2] --set max_depth=3" +
                          " --set threads=2 --set 'adaptive={\"threshold\":0.1,\"min_spp\":8,\"max_spp\":128}'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::vector<float> spp = exr_channel(served, "spp");
  ASSERT_EQ(spp.size(), 24u * 24u);
  EXPECT_EQ(spp, exr_channel(cli, "spp"));
  EXPECT_EQ(exr_channel(served, "R"), exr_channel(cli, "R"));
  const auto [lo, hi] = std::minmax_element(spp.begin(), spp.end());
  EXPECT_EQ(st["spp_per_pixel"]["min"].get<double>(), *lo);
  EXPECT_EQ(st["spp_per_pixel"]["max"].get<double>(), *hi);
  EXPECT_LT(*lo, *hi) << "threshold too loose or tight to vary the counts";
  std::filesystem::remove(served);
  std::filesystem::remove(cli);
}

TEST(ServerAdaptive, BadAdaptiveObjectIs422NamingTheMember) {
  TestServer s;
  auto c = s.client();
  nlohmann::json cfg = tiny_config();
  cfg["adaptive"] = {{"threshold", 0.1}, {"min_spp", 1}};
  auto r = post_json(c, "/v1/render", render_body(inline_box(), cfg));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(error_field(r), "config.adaptive.min_spp");
  cfg["adaptive"] = {{"min_spp", 4}};
  r = post_json(c, "/v1/render", render_body(inline_box(), cfg));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(error_field(r), "config.adaptive.threshold");
}

}  // namespace
}  // namespace tessera::test

// The config's `reference` is confined to the scene's folder; a reference of
// the wrong size is refused with a message naming the field.
#include "io/exr_io.h"
#include "core/input_error.h"
#include "io/reference_image.h"
#include "render/config_reference.h"
#include "render/render_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace tessera {
namespace {
namespace fs = std::filesystem;

class ReferenceImageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("tessera-ref-test-" + std::to_string(::getpid()));
    fs::create_directories(root_ / "scene" / "refs");
    write_exr((root_ / "scene" / "refs" / "ref.exr").string(), RgbImage{4, 2, std::vector<float>(24, 0.5f)});
    write_exr((root_ / "outside.exr").string(), RgbImage{4, 2, std::vector<float>(24, 0.5f)});
    fs::create_symlink(root_ / "outside.exr", root_ / "scene" / "link.exr");
  }
  void TearDown() override { fs::remove_all(root_); }

  InputError::Kind refused(const std::string& name) {
    try {
      (void)resolve_inside_folder(root_ / "scene", name, "config.reference");
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "config.reference");
      return e.kind();
    }
    ADD_FAILURE() << "'" << name << "' was accepted";
    return InputError::Kind::Malformed;
  }

  fs::path root_;
};

TEST_F(ReferenceImageTest, ResolvesAFileInsideTheFolder) {
  EXPECT_EQ(resolve_inside_folder(root_ / "scene", "refs/ref.exr", "f"), fs::canonical(root_ / "scene/refs/ref.exr"));
  EXPECT_EQ(resolve_inside_folder(root_ / "scene", "refs/../refs/ref.exr", "f"), fs::canonical(root_ / "scene/refs/ref.exr"));
}

TEST_F(ReferenceImageTest, RefusesPathsLeadingOutside) {
  EXPECT_EQ(refused("../outside.exr"), InputError::Kind::Forbidden);
  EXPECT_EQ(refused((root_ / "outside.exr").string()), InputError::Kind::Forbidden);
  EXPECT_EQ(refused("link.exr"), InputError::Kind::Forbidden);  // a symlink pointing out
  EXPECT_EQ(refused(""), InputError::Kind::Forbidden);
  EXPECT_EQ(refused("refs"), InputError::Kind::NotFound);  // a folder, not a file
  EXPECT_EQ(refused("refs/none.exr"), InputError::Kind::NotFound);
}

TEST_F(ReferenceImageTest, LoadsTheConfigReferenceAndChecksItsSize) {
  RenderConfig c;
  c.width = 4;
  c.height = 2;
  EXPECT_FALSE(load_config_reference(c, root_ / "scene").has_value());
  c.reference = "refs/ref.exr";
  const auto img = load_config_reference(c, root_ / "scene");
  ASSERT_TRUE(img.has_value());
  EXPECT_EQ(img->rgb.size(), 24u);
  c.width = 5;
  try {
    (void)load_config_reference(c, root_ / "scene");
    FAIL() << "a 4x2 reference was accepted for a 5x2 render";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "config.reference");
    EXPECT_NE(std::string(e.what()).find("4x2"), std::string::npos) << e.what();
  }
}

TEST(ProgressiveConfigKeys, ValidatedAndRoundTripped) {
  RenderConfig c;
  EXPECT_FALSE(c.progressive());
  c.set("time_limit_s", 2.5);
  c.set("target_relmse", 0.01);
  c.set("max_spp", 256);
  c.set("reference", "refs/ref.exr");
  EXPECT_TRUE(c.progressive());
  const RenderConfig back = RenderConfig::from_json(c.to_json());
  EXPECT_EQ(back.time_limit_s, 2.5);
  EXPECT_EQ(back.target_relmse, 0.01);
  EXPECT_EQ(back.max_spp, 256u);
  EXPECT_EQ(back.reference, "refs/ref.exr");
  for (const auto& [key, value] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"time_limit_s", -1}, {"time_limit_s", "5"}, {"target_relmse", -0.1}, {"max_spp", -2}, {"reference", 3}}) {
    try {
      c.set(key, value);
      ADD_FAILURE() << key << " = " << value.dump() << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "config." + key);
    }
  }
}

}  // namespace
}  // namespace tessera

// Loading environment maps: EXR and Radiance HDR from files and from memory
// read back what was written; bad texels, sizes, channel counts, missing
// files and garbage bytes are refused with an InputError naming the caller's
// field, and no corruption of a valid file crashes or escapes as another error.
#include "io/environment_image.h"
#include "core/input_error.h"
#include "core/pcg32.h"
#include "io/exr_io.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace tessera {
namespace {
namespace fs = std::filesystem;

constexpr const char* kField = "config.environment.image";

RgbImage ramp(int w, int h) {
  RgbImage img{w, h, std::vector<float>(size_t(w) * size_t(h) * 3)};
  for (size_t k = 0; k < img.rgb.size(); ++k) img.rgb[k] = 0.25f * float(k % 7) + 0.01f * float(k / 3);
  return img;
}

std::vector<uint8_t> read_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, std::span<const uint8_t> b) {
  std::ofstream f(p, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

/// Writes `nch` float channels with OpenImageIO (for formats and channel counts write_exr does not make).
void write_oiio(const fs::path& p, int w, int h, int nch, const std::vector<float>& px) {
  auto out = OIIO::ImageOutput::create(p.string());
  ASSERT_TRUE(out) << OIIO::geterror();
  ASSERT_TRUE(out->open(p.string(), OIIO::ImageSpec(w, h, nch, OIIO::TypeDesc::FLOAT))) << out->geterror();
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data())) << out->geterror();
  ASSERT_TRUE(out->close());
}

class EnvironmentImageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tessera-envimage-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path path(const std::string& name) const { return dir_ / name; }

  /// The kind of the InputError `fn` throws, checking it names kField; fails if it throws nothing.
  template <typename Fn>
  InputError::Kind refused(Fn&& fn, const std::string& expect_in_message = {}) {
    try {
      (void)fn();
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), kField) << e.what();
      if (!expect_in_message.empty()) {
        EXPECT_NE(std::string(e.what()).find(expect_in_message), std::string::npos) << e.what();
      }
      return e.kind();
    }
    ADD_FAILURE() << "accepted";
    return InputError::Kind::Forbidden;
  }

  InputError::Kind refused_file(const std::string& name, const std::string& expect_in_message = {},
                                const EnvironmentImageLimits& limits = {}) {
    return refused([&] { return read_environment_image(path(name).string(), kField, limits); }, expect_in_message);
  }

  fs::path dir_;
};

TEST_F(EnvironmentImageTest, ReadsAnExrFileAndTheSameBytesFromMemory) {
  const RgbImage img = ramp(8, 4);
  write_exr(path("env.exr").string(), img);
  const RgbImage a = read_environment_image(path("env.exr").string(), kField);
  EXPECT_EQ(a.width, 8);
  EXPECT_EQ(a.height, 4);
  EXPECT_EQ(a.rgb, img.rgb);
  const RgbImage b = decode_environment_image(read_bytes(path("env.exr")), kField);
  EXPECT_EQ(b.rgb, img.rgb);
  ExrOptions half;
  half.half = true;
  const RgbImage c = decode_environment_image(encode_exr(img, half), kField);
  ASSERT_EQ(c.rgb.size(), img.rgb.size());
  for (size_t k = 0; k < img.rgb.size(); ++k) EXPECT_NEAR(c.rgb[k], img.rgb[k], 1e-3f * (1.0f + img.rgb[k]));
}

TEST_F(EnvironmentImageTest, ReadsARadianceHdrFileAndFromMemory) {
  const RgbImage img = ramp(6, 3);
  write_oiio(path("env.hdr"), 6, 3, 3, img.rgb);
  for (const RgbImage& r : {read_environment_image(path("env.hdr").string(), kField),
                            decode_environment_image(read_bytes(path("env.hdr")), kField)}) {
    EXPECT_EQ(r.width, 6);
    EXPECT_EQ(r.height, 3);
    ASSERT_EQ(r.rgb.size(), img.rgb.size());
    for (size_t k = 0; k < img.rgb.size(); ++k) {  // RGBE: 8-bit mantissas under the pixel's largest channel's exponent
      const size_t p = k / 3 * 3;
      const float largest = std::max({img.rgb[p], img.rgb[p + 1], img.rgb[p + 2]});
      EXPECT_NEAR(r.rgb[k], img.rgb[k], largest / 128.0f) << k;
    }
  }
}

TEST_F(EnvironmentImageTest, OneChannelIsGreyTwoAreRefusedMoreKeepTheFirstThree) {
  write_oiio(path("grey.exr"), 2, 1, 1, {0.5f, 2.0f});
  const RgbImage g = read_environment_image(path("grey.exr").string(), kField);
  EXPECT_EQ(g.rgb, (std::vector<float>{0.5f, 0.5f, 0.5f, 2.0f, 2.0f, 2.0f}));
  write_oiio(path("two.exr"), 2, 1, 2, {0.5f, 1.0f, 2.0f, 1.0f});
  EXPECT_EQ(refused_file("two.exr", "2 channels"), InputError::Kind::Invalid);
  write_oiio(path("rgba.exr"), 1, 1, 4, {0.1f, 0.2f, 0.3f, 0.0f});
  EXPECT_EQ(read_environment_image(path("rgba.exr").string(), kField).rgb, (std::vector<float>{0.1f, 0.2f, 0.3f}));
}

TEST_F(EnvironmentImageTest, EightBitSrgbIsLinearised) {
  auto out = OIIO::ImageOutput::create("png");
  ASSERT_TRUE(out);
  const fs::path p = path("ldr.png");
  ASSERT_TRUE(out->open(p.string(), OIIO::ImageSpec(1, 1, 3, OIIO::TypeDesc::UINT8)));
  const uint8_t px[3] = {0, 128, 255};
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px));
  ASSERT_TRUE(out->close());
  const RgbImage r = read_environment_image(p.string(), kField);
  EXPECT_NEAR(r.rgb[0], 0.0f, 1e-6f);
  EXPECT_NEAR(r.rgb[1], 0.2158605f, 1e-4f);  // sRGB 128/255 decoded
  EXPECT_NEAR(r.rgb[2], 1.0f, 1e-5f);
}

TEST_F(EnvironmentImageTest, RefusesBadTexelsNamingTheField) {
  const auto with = [&](float v) {
    RgbImage img = ramp(4, 2);
    img.rgb[3 * 5 + 1] = v;  // texel (1, 1), green
    write_exr(path("bad.exr").string(), img);
    return img;
  };
  with(NAN);
  EXPECT_EQ(refused_file("bad.exr", "texel (1, 1) G is NaN"), InputError::Kind::Invalid);
  with(INFINITY);
  EXPECT_EQ(refused_file("bad.exr", "infinite"), InputError::Kind::Invalid);
  with(-0.5f);
  EXPECT_EQ(refused_file("bad.exr", "-0.5"), InputError::Kind::Invalid);
  with(2e7f);
  EXPECT_EQ(refused_file("bad.exr", "at most 1e+07"), InputError::Kind::Invalid);
  const RgbImage big = with(5e6f);  // below the limit: accepted
  EXPECT_EQ(read_environment_image(path("bad.exr").string(), kField).rgb, big.rgb);
  EXPECT_EQ(refused([&] { return decode_environment_image(encode_exr(with(NAN)), kField); }, "NaN"),
            InputError::Kind::Invalid);
}

TEST_F(EnvironmentImageTest, ChecksTheSizeFromTheHeaderBeforeDecoding) {
  write_exr(path("env.exr").string(), ramp(64, 32));
  EXPECT_EQ(refused_file("env.exr", "64x32, over the limit of 1000 pixels", {.max_pixels = 1000}),
            InputError::Kind::Invalid);
  EXPECT_EQ(refused_file("env.exr", "over the limit of 40 pixels per side", {.max_dimension = 40}),
            InputError::Kind::Invalid);
  // A header that promises more than the file holds: refused for its size, so
  // the limit was applied before a single pixel was read.
  const std::vector<uint8_t> bytes = read_bytes(path("env.exr"));
  const std::vector<uint8_t> head(bytes.begin(), bytes.begin() + std::ptrdiff_t(bytes.size() / 2));
  EXPECT_EQ(refused([&] { return decode_environment_image(head, kField, {.max_pixels = 1000}); }, "over the limit"),
            InputError::Kind::Invalid);
  // Radiance HDR headers are text: one claiming 10⁵ × 10⁵ pixels, with none.
  const std::string huge = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n";
  const std::vector<uint8_t> hb(huge.begin(), huge.end());
  EXPECT_EQ(refused([&] { return decode_environment_image(hb, kField); }), InputError::Kind::Invalid);
  write_bytes(path("huge.hdr"), hb);
  EXPECT_EQ(refused_file("huge.hdr", "over the limit"), InputError::Kind::Invalid);
}

TEST_F(EnvironmentImageTest, MissingFilesAndNonImagesAreRefused) {
  EXPECT_EQ(refused_file("none.exr", "no such image file"), InputError::Kind::NotFound);
  fs::create_directories(path("folder.exr"));
  EXPECT_EQ(refused_file("folder.exr"), InputError::Kind::NotFound);
  const std::string text = "this is not an image\n";
  write_bytes(path("text.exr"), std::vector<uint8_t>(text.begin(), text.end()));
  EXPECT_EQ(refused_file("text.exr", "not a readable image"), InputError::Kind::Malformed);
  write_bytes(path("empty.hdr"), {});
  EXPECT_EQ(refused_file("empty.hdr"), InputError::Kind::Malformed);
  EXPECT_EQ(refused([&] { return decode_environment_image({}, kField); }), InputError::Kind::Malformed);
  EXPECT_EQ(refused([&] { return decode_environment_image(std::vector<uint8_t>(text.begin(), text.end()), kField); },
                    "not an OpenEXR or Radiance HDR"),
            InputError::Kind::Malformed);
  // A PNG is an image, but not one memory may hand to a reader other than EXR's or HDR's.
  auto out = OIIO::ImageOutput::create("png");
  ASSERT_TRUE(out && out->open(path("x.png").string(), OIIO::ImageSpec(1, 1, 3, OIIO::TypeDesc::UINT8)));
  const uint8_t px[3] = {1, 2, 3};
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px) && out->close());
  EXPECT_EQ(refused([&] { return decode_environment_image(read_bytes(path("x.png")), kField); }),
            InputError::Kind::Malformed);
}

TEST_F(EnvironmentImageTest, ShownNameHidesThePath) {
  try {
    (void)read_environment_image(path("none.exr").string(), kField, {}, "sky.exr");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find(dir_.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sky.exr"), std::string::npos) << e.what();
  }
}

/// Every corruption of a valid file either decodes to a valid map or is an
/// InputError naming the field; nothing else escapes, nothing crashes.
void fuzz(const std::vector<uint8_t>& valid, uint64_t seed, int trials) {
  Pcg32 rng(seed, 5);
  int refused = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<uint8_t> b = valid;
    switch (t % 3) {
      case 0: b.resize(rng.next_u32() % b.size()); break;  // truncated
      case 1:                                              // bytes overwritten
        for (int k = 0, n = 1 + int(rng.next_u32() % 8); k < n; ++k) b[rng.next_u32() % b.size()] = uint8_t(rng.next_u32());
        break;
      default:  // random bytes after the magic number
        for (size_t k = 4; k < b.size(); ++k) b[k] = uint8_t(rng.next_u32());
        break;
    }
    try {
      const RgbImage img = decode_environment_image(b, kField);
      for (float v : img.rgb) ASSERT_TRUE(v >= 0.0f && v <= 1e7f);
      ASSERT_EQ(img.rgb.size(), size_t(img.width) * size_t(img.height) * 3);
    } catch (const InputError& e) {
      ASSERT_EQ(e.field(), kField);
      ++refused;
    }
  }
  EXPECT_GT(refused, trials / 3);
}

TEST_F(EnvironmentImageTest, GarbageBytesAreRefusedNeverCrash) {
  fuzz(encode_exr(ramp(16, 8)), 1, 300);
  write_oiio(path("env.hdr"), 16, 8, 3, ramp(16, 8).rgb);
  fuzz(read_bytes(path("env.hdr")), 2, 300);
}

}  // namespace
}  // namespace tessera

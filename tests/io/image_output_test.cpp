// Image outputs: the extension picks the format, PNG/JPEG hold the display
// transform's 8-bit codes (checked against the formula computed here in
// double), EXR holds the floats bit for bit with extra named channels, the
// tone curves hit their known points, output paths are checked up front, and
// staged outputs appear all together or not at all.
#include "core/input_error.h"
#include "io/image_output.h"
#include "io/output_files.h"
#include "io/tonemap.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace tessera {
namespace {

namespace fs = std::filesystem;

class ImageOutputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() /
           ("tessera-image-output-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  /// Every file in the folder, for "nothing else was left behind".
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// A 7x5 image covering black, the linear toe, mid tones, 1, above 1, and
/// values the encoder must make safe (negative, NaN, +inf).
RgbImage known_image() {
  RgbImage img;
  img.width = 7;
  img.height = 5;
  for (int i = 0; i < img.width * img.height * 3; ++i) img.rgb.push_back(float(i % 23) * 0.0537f + float(i % 5) * 0.0011f);
  img.rgb[0] = 0.0f;
  img.rgb[1] = 0.002f;
  img.rgb[2] = 1.0f;
  img.rgb[3] = 7.5f;
  img.rgb[4] = -0.25f;
  img.rgb[5] = std::numeric_limits<float>::quiet_NaN();
  img.rgb[6] = std::numeric_limits<float>::infinity();
  return img;
}

/// The reference: round(255 * sRGB(clamp(2^e * x))), in double.
int expected_clamp_code(float x, double exposure) {
  double v = double(x) * std::exp2(exposure);
  if (!(v > 0.0)) v = 0.0;
  if (v > 1.0) v = 1.0;
  const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
  return int(std::lround(255.0 * s));
}

struct Decoded {
  std::string format;
  OIIO::ImageSpec spec;
  std::vector<uint8_t> codes;
};

Decoded decode8(const std::string& file) {
  auto in = OIIO::ImageInput::open(file);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  Decoded d{in->format_name(), in->spec(), {}};
  d.codes.resize(size_t(d.spec.width) * d.spec.height * d.spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, d.spec.nchannels, OIIO::TypeDesc::UINT8, d.codes.data())) << in->geterror();
  in->close();
  return d;
}

TEST(ImageFormat, TheExtensionPicksTheFormat) {
  EXPECT_EQ(image_format_of("a/b/out.exr"), ImageFormat::Exr);
  EXPECT_EQ(image_format_of("out.png"), ImageFormat::Png);
  EXPECT_EQ(image_format_of("OUT.PNG"), ImageFormat::Png);
  EXPECT_EQ(image_format_of("x.jpg"), ImageFormat::Jpeg);
  EXPECT_EQ(image_format_of("x.JPEG"), ImageFormat::Jpeg);
  EXPECT_EQ(image_format_of("x.tif"), std::nullopt);
  EXPECT_EQ(image_format_of("x.exr.tmp"), std::nullopt);
  EXPECT_EQ(image_format_of("noextension"), std::nullopt);
  EXPECT_EQ(image_format_of("dir/.png"), std::nullopt) << "a hidden file has no extension";
  EXPECT_EQ(image_format_of("dir.png/out"), std::nullopt) << "the folder's dot is not the file's";
  EXPECT_EQ(accepted_image_extensions(), ".exr, .png, .jpg or .jpeg");
  try {
    (void)image_format_for("render.tif", "-o");
    FAIL() << "a .tif was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "-o");
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("-o: ", 0), 0u) << m;
    for (const char* n : {"render.tif", ".exr", ".png", ".jpg", ".jpeg"}) EXPECT_NE(m.find(n), std::string::npos) << m;
  }
}

TEST(Tonemap, NamesComeFromOneTable) {
  EXPECT_EQ(parse_tonemap("clamp"), Tonemap::Clamp);
  EXPECT_EQ(parse_tonemap("aces"), Tonemap::Aces);
  EXPECT_EQ(parse_tonemap("ACES"), std::nullopt);
  EXPECT_EQ(parse_tonemap("filmic"), std::nullopt);
  for (const TonemapInfo& t : kTonemaps) EXPECT_EQ(parse_tonemap(tonemap_name(t.tonemap)), t.tonemap);
  EXPECT_EQ(tonemap_choices(), "\"clamp\" or \"aces\"");
  try {
    (void)tonemap_from_name("reinhard", "--tonemap");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--tonemap");
    EXPECT_NE(std::string(e.what()).find("\"clamp\" or \"aces\", got 'reinhard'"), std::string::npos) << e.what();
  }
}

TEST(Tonemap, ExposureIsFiniteAndBounded) {
  for (double ok : {0.0, -64.0, 64.0, 2.5}) EXPECT_NO_THROW(check_exposure(ok, "exposure")) << ok;
  for (double bad : {64.5, -100.0, std::numeric_limits<double>::infinity(), std::nan("")})
    EXPECT_THROW(check_exposure(bad, "exposure"), InputError) << bad;
}

float curve(float x, Tonemap t, double exposure = 0.0) {
  const float in[3] = {x, x, x};
  float out[3];
  tonemap_pixel(in, {exposure, t}, out);
  // Grey stays grey (ACES's output matrix rows sum to 1 within 1e-5).
  EXPECT_NEAR(out[0], out[1], 2e-5f);
  EXPECT_NEAR(out[0], out[2], 2e-5f);
  return out[0];
}

TEST(Tonemap, ClampKnownPoints) {
  EXPECT_EQ(curve(0.0f, Tonemap::Clamp), 0.0f);
  EXPECT_EQ(curve(0.25f, Tonemap::Clamp), 0.25f);
  EXPECT_EQ(curve(1.0f, Tonemap::Clamp), 1.0f);
  EXPECT_EQ(curve(3.0f, Tonemap::Clamp), 1.0f);
  EXPECT_EQ(curve(0.25f, Tonemap::Clamp, 2.0), 1.0f);
  EXPECT_EQ(curve(0.25f, Tonemap::Clamp, -1.0), 0.125f);
  EXPECT_EQ(curve(-1.0f, Tonemap::Clamp), 0.0f);
  EXPECT_EQ(curve(std::nanf(""), Tonemap::Clamp), 0.0f);
  EXPECT_EQ(srgb_oetf(0.0f), 0.0f);
  EXPECT_NEAR(srgb_oetf(1.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(srgb_oetf(0.18f), 0.46135f, 1e-4f);  // the familiar 118/255 of mid grey
}

/// Hill's ACESFitted (BakingLab ACES.hlsl), restated here in double from the
/// published constants.
void reference_aces(const double c[3], double out[3]) {
  const double in_m[3][3] = {{0.59719, 0.35458, 0.04823}, {0.07600, 0.90834, 0.01566}, {0.02840, 0.13383, 0.83777}};
  const double out_m[3][3] = {
      {1.60475, -0.53108, -0.07367}, {-0.10208, 1.10813, -0.00605}, {-0.00327, -0.07276, 1.07602}};
  double v[3];
  for (int i = 0; i < 3; ++i) {
    const double x = in_m[i][0] * c[0] + in_m[i][1] * c[1] + in_m[i][2] * c[2];
    v[i] = (x * (x + 0.0245786) - 0.000090537) / (x * (0.983729 * x + 0.4329510) + 0.238081);
  }
  for (int i = 0; i < 3; ++i)
    out[i] = std::clamp(out_m[i][0] * v[0] + out_m[i][1] * v[1] + out_m[i][2] * v[2], 0.0, 1.0);
}

TEST(Tonemap, AcesMatchesThePublishedFit) {
  // Mid grey: ACES renders scene 18% at about 10.6% display luminance.
  const double grey[3] = {0.18, 0.18, 0.18};
  double ref[3];
  reference_aces(grey, ref);
  EXPECT_NEAR(ref[0], 0.10559, 1e-5);
  EXPECT_NEAR(curve(0.18f, Tonemap::Aces), ref[0], 2e-6);
  // A saturated colour, channel by channel.
  const double orange[3] = {0.8, 0.2, 0.05};
  reference_aces(orange, ref);
  float in[3] = {0.8f, 0.2f, 0.05f}, out[3];
  tonemap_pixel(in, {0.0, Tonemap::Aces}, out);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(out[i], ref[i], 2e-6) << i;
  // Exposure comes first: +1 stop of 0.09 is 0.18.
  EXPECT_NEAR(curve(0.09f, Tonemap::Aces, 1.0), curve(0.18f, Tonemap::Aces), 1e-7);
}

TEST(Tonemap, AcesKnownPointsAndMonotonic) {
  EXPECT_EQ(curve(0.0f, Tonemap::Aces), 0.0f);
  EXPECT_EQ(curve(-3.0f, Tonemap::Aces), 0.0f);
  EXPECT_EQ(curve(std::nanf(""), Tonemap::Aces), 0.0f);
  EXPECT_EQ(curve(1e4f, Tonemap::Aces), 1.0f) << "the shoulder reaches white";
  EXPECT_EQ(curve(std::numeric_limits<float>::infinity(), Tonemap::Aces), 1.0f);
  EXPECT_LT(curve(1.0f, Tonemap::Aces), 1.0f) << "1.0 is not clipped";
  float prev = -1.0f;
  for (float x = 0.0f; x < 64.0f; x = x * 1.05f + 1e-4f) {
    const float y = curve(x, Tonemap::Aces);
    EXPECT_GE(y, prev) << "at " << x;
    prev = y;
  }
  prev = -1.0f;
  for (float x = 0.0f; x < 2.0f; x += 0.001f) {
    const float y = curve(x, Tonemap::Clamp);
    EXPECT_GE(y, prev) << "at " << x;
    prev = y;
  }
}

TEST_F(ImageOutputTest, PngHoldsTheClampedSrgbCodes) {
  const RgbImage img = known_image();
  for (double exposure : {0.0, 1.5, -2.0}) {
    const std::string file = path("known.png");
    ImageOutputOptions opt;
    opt.display.exposure = exposure;
    opt.comment = "tessera: 7x5, 1 spp";
    write_image(file, ImageFormat::Png, img, opt);
    const Decoded d = decode8(file);
    EXPECT_EQ(d.format, std::string("png"));
    EXPECT_EQ(d.spec.format, OIIO::TypeDesc::UINT8);
    EXPECT_EQ(d.spec.nchannels, 3);
    EXPECT_EQ(d.spec.width, 7);
    EXPECT_EQ(d.spec.height, 5);
    EXPECT_EQ(d.spec.get_string_attribute("ImageDescription"), "tessera: 7x5, 1 spp");
    ASSERT_EQ(d.codes.size(), img.rgb.size());
    for (size_t i = 0; i < img.rgb.size(); ++i)
      ASSERT_EQ(int(d.codes[i]), expected_clamp_code(img.rgb[i], exposure)) << "value " << img.rgb[i] << " at " << i
                                                                             << ", exposure " << exposure;
    // The in-memory encoder is the same encoder.
    EXPECT_EQ(slurp(file), std::string(reinterpret_cast<const char*>(encode_png(img, exposure, Tonemap::Clamp,
                                                                                  opt.comment).data()),
                                       encode_png(img, exposure, Tonemap::Clamp, opt.comment).size()));
  }
}

TEST_F(ImageOutputTest, PngWithAcesHoldsTheCurve) {
  const RgbImage img = known_image();
  const std::string file = path("aces.png");
  ImageOutputOptions opt;
  opt.display.tonemap = Tonemap::Aces;
  write_image(file, ImageFormat::Png, img, opt);
  const Decoded d = decode8(file);
  ASSERT_EQ(d.codes.size(), img.rgb.size());
  for (size_t p = 0; p < img.rgb.size(); p += 3) {
    double c[3], ref[3];
    for (int i = 0; i < 3; ++i) {
      const float x = img.rgb[p + i];
      c[i] = x > 0.0f ? std::min(double(x), 1e6) : 0.0;  // NaN and negatives are black, +inf is white
    }
    reference_aces(c, ref);
    for (int i = 0; i < 3; ++i) {
      const double s = ref[i] <= 0.0031308 ? 12.92 * ref[i] : 1.055 * std::pow(ref[i], 1.0 / 2.4) - 0.055;
      EXPECT_NEAR(int(d.codes[p + i]), 255.0 * s, 0.5 + 1e-3) << "pixel " << p / 3 << " channel " << i;
    }
  }
}

TEST_F(ImageOutputTest, JpegIsEightBitSrgb) {
  // A smooth ramp, so JPEG's loss stays small.
  RgbImage img;
  img.width = 32;
  img.height = 16;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c) img.rgb.push_back(float(x) / 31.0f * (c == 0 ? 1.0f : c == 1 ? 0.5f : 0.25f));
  for (const char* name : {"ramp.jpg", "ramp.jpeg"}) {
    const std::string file = path(name);
    ImageOutputOptions opt;
    opt.comment = "tessera: ramp";
    write_image(file, image_format_for(file, "-o"), img, opt);
    const Decoded d = decode8(file);
    EXPECT_EQ(d.format, std::string("jpeg"));
    EXPECT_EQ(d.spec.nchannels, 3);
    EXPECT_EQ(d.spec.format, OIIO::TypeDesc::UINT8);
    EXPECT_EQ(d.spec.get_string_attribute("ImageDescription"), "tessera: ramp");
    double worst = 0.0;
    for (size_t i = 0; i < img.rgb.size(); ++i)
      worst = std::max(worst, std::fabs(double(d.codes[i]) - expected_clamp_code(img.rgb[i], 0.0)));
    EXPECT_LE(worst, 6.0) << "quality 95 on a ramp";
  }
}

TEST_F(ImageOutputTest, ExrHoldsTheFloatsBitForBitWithExtraChannels) {
  RgbImage img = known_image();
  img.rgb[5] = 0.125f;  // NaN compares unequal to itself; bits are checked below anyway
  const size_t n = size_t(img.width) * img.height;
  std::vector<ChannelPlane> extra = {{"A", {}}, {"albedo.R", {}}, {"N.X", {}}, {"Z", {}}};
  for (size_t e = 0; e < extra.size(); ++e)
    for (size_t i = 0; i < n; ++i) extra[e].values.push_back(float(i) * 0.37f + float(e) - 1.5f);
  const std::string file = path("aov.exr");
  ImageOutputOptions opt;
  opt.exr.attributes = {{"spp", 4}};
  write_image(file, ImageFormat::Exr, img, opt, extra);

  auto in = OIIO::ImageInput::open(file);
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec spec = in->spec();
  EXPECT_EQ(spec.nchannels, 7);
  EXPECT_EQ(spec.format, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(spec.get_float_attribute("tessera:spp"), 4.0f);
  std::vector<float> all(n * size_t(spec.nchannels));
  ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data()));
  in->close();
  const auto channel = [&](const std::string& name) {
    for (int c = 0; c < spec.nchannels; ++c)
      if (spec.channelnames[size_t(c)] == name) return c;
    ADD_FAILURE() << "no channel " << name;
    return 0;
  };
  for (int c = 0; c < 3; ++c) {
    const int k = channel(std::string(1, "RGB"[c]));
    for (size_t i = 0; i < n; ++i)
      ASSERT_EQ(std::memcmp(&all[i * spec.nchannels + size_t(k)], &img.rgb[i * 3 + size_t(c)], 4), 0) << c << " " << i;
  }
  for (const ChannelPlane& p : extra) {
    const int k = channel(p.name);
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(all[i * spec.nchannels + size_t(k)], p.values[i]) << p.name << " " << i;
  }

  // Only an EXR takes them, and each must fit the image.
  EXPECT_THROW(write_image(path("aov.png"), ImageFormat::Png, img, opt, extra), std::invalid_argument);
  std::vector<ChannelPlane> short_plane = {{"A", std::vector<float>(n - 1)}};
  EXPECT_THROW(write_image(file, ImageFormat::Exr, img, opt, short_plane), std::invalid_argument);
  std::vector<ChannelPlane> clash = {{"G", std::vector<float>(n)}};
  EXPECT_THROW(write_image(file, ImageFormat::Exr, img, opt, clash), std::invalid_argument);
}

TEST_F(ImageOutputTest, CheckOutputPathNamesTheField) {
  const auto expect_refused = [](const std::string& p, const std::string& field, InputError::Kind kind,
                                 const std::string& needle) {
    try {
      check_output_path(p, field);
      ADD_FAILURE() << p << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field);
      EXPECT_EQ(int(e.kind()), int(kind)) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  };
  EXPECT_NO_THROW(check_output_path(path("new.exr"), "-o"));
  std::ofstream(path("old.exr")) << "old";
  EXPECT_NO_THROW(check_output_path(path("old.exr"), "-o")) << "an existing file is replaced";
  expect_refused(path("missing/out.exr"), "-o", InputError::Kind::NotFound, "does not exist");
  expect_refused(dir_.string(), "--stats", InputError::Kind::Invalid, "is a directory");
  expect_refused(path("old.exr") + "/out.exr", "-o", InputError::Kind::Invalid, "is not a directory");
  expect_refused(path("sub") + "/", "-o", InputError::Kind::Invalid, "not a file");
  expect_refused("/dev/null", "--stats", InputError::Kind::Invalid, "not a regular file");
  EXPECT_THROW(check_output_path("", "-o"), InputError);
  if (::geteuid() != 0) {  // root writes anywhere; the CLI test covers this case as an unprivileged user
    fs::create_directories(path("locked"));
    fs::permissions(path("locked"), fs::perms::owner_read | fs::perms::owner_exec);
    expect_refused(path("locked/out.exr"), "-o", InputError::Kind::Forbidden, "not writable");
    fs::permissions(path("locked"), fs::perms::owner_all);
    fs::remove(path("locked"));
  }
  EXPECT_EQ(listing(), std::vector<std::string>{"old.exr"}) << "checking writes nothing";
}

TEST_F(ImageOutputTest, StagedOutputsAppearTogetherOnCommit) {
  std::ofstream(path("a.txt")) << "old a";
  {
    StagedOutputs staged;
    staged.stage_text(path("a.txt"), "new a");
    staged.stage_text(path("b.txt"), "new b");
    EXPECT_EQ(slurp(path("a.txt")), "old a") << "nothing moves before commit";
    EXPECT_FALSE(fs::exists(path("b.txt")));
    EXPECT_TRUE(fs::exists(staging_path(path("a.txt"))));
    EXPECT_EQ(fs::path(staging_path(path("a.txt"))).filename().string(),
              ".a.txt.tmp-" + std::to_string(::getpid()));
    // A second name for the same file would share its temporary.
    EXPECT_THROW(staged.stage_text(dir_.string() + "/./a.txt", "x"), std::invalid_argument);
    staged.commit();
  }
  EXPECT_EQ(slurp(path("a.txt")), "new a");
  EXPECT_EQ(slurp(path("b.txt")), "new b");
  EXPECT_EQ(listing(), (std::vector<std::string>{"a.txt", "b.txt"}));
}

TEST_F(ImageOutputTest, AFailedOutputLeavesEveryTargetAsItWas) {
  std::ofstream(path("image.png")) << "old image";
  const RgbImage img = known_image();
  {
    StagedOutputs staged;
    staged.stage(path("image.png"), [&](const std::string& tmp) { write_image(tmp, ImageFormat::Png, img, {}); });
    try {
      staged.stage(path("stats.json"), [&](const std::string& tmp) {
        std::ofstream(tmp) << "half a JSON";
        throw std::runtime_error(tmp + ": disk full");
      });
      FAIL() << "the failure was swallowed";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path("stats.json") + ": ", 0), 0u) << "names the target: " << e.what();
    }
  }  // not committed: the destructor removes the image's temporary too
  EXPECT_EQ(slurp(path("image.png")), "old image");
  EXPECT_EQ(listing(), std::vector<std::string>{"image.png"}) << "no temporary left behind";

  // A target that became a directory since it was checked stops the commit
  // before any rename.
  {
    StagedOutputs staged;
    staged.stage_text(path("image.png"), "new image");
    staged.stage_text(path("later"), "x");
    fs::create_directories(path("later"));
    EXPECT_THROW(staged.commit(), std::runtime_error);
  }
  EXPECT_EQ(slurp(path("image.png")), "old image");
  EXPECT_EQ(listing(), (std::vector<std::string>{"image.png", "later"}));
}

TEST_F(ImageOutputTest, CommitReplacesTheFileRatherThanRewritingIt) {
  std::ofstream(path("out.exr")) << "old";
  fs::create_hard_link(path("out.exr"), path("link-to-old"));
  StagedOutputs staged;
  staged.stage(path("out.exr"), [&](const std::string& tmp) { write_image(tmp, ImageFormat::Exr, known_image(), {}); });
  staged.commit();
  EXPECT_EQ(slurp(path("link-to-old")), "old") << "a new file was renamed in; the old one was not written over";
  EXPECT_EQ(read_image(path("out.exr")).width, 7);
}

}  // namespace
}  // namespace tessera

#include "io/environment_image.h"

#include "core/input_error.h"
#include "core/input_file.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

namespace tessera {
namespace {

using Kind = InputError::Kind;

/// As any file a scene reads (LoadOptions::max_file_bytes).
constexpr uint64_t kMaxEnvironmentFileBytes = 1ull << 31;

/// OIIO's messages name the file by its full path; callers may show another name.
std::string hide_path(std::string msg, const std::string& path, const std::string& shown) {
  if (path.empty() || path == shown) return msg;
  for (size_t at = msg.find(path); at != std::string::npos; at = msg.find(path, at + shown.size()))
    msg.replace(at, path.size(), shown);
  return msg;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

std::string number(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", double(v));
  return buf;
}

const char* channel_name(int c) { return c == 0 ? "R" : c == 1 ? "G" : "B"; }

/// Checks the opened image's header against the limits, then decodes and
/// checks its texels. `name` is what messages call the image.
RgbImage read_checked(OIIO::ImageInput& in, const std::string& field, const std::string& name,
                      const EnvironmentImageLimits& limits, const std::string& path) {
  const OIIO::ImageSpec& spec = in.spec();
  const std::string size = std::to_string(spec.width) + "x" + std::to_string(spec.height);
  if (spec.deep) throw InputError(Kind::Invalid, field, "'" + name + "' is a deep image; expected a flat RGB map");
  if (spec.depth > 1) throw InputError(Kind::Invalid, field, "'" + name + "' is a volume; expected a 2D map");
  if (spec.width <= 0 || spec.height <= 0) throw InputError(Kind::Invalid, field, "'" + name + "' has no pixels");
  if (spec.width > limits.max_dimension || spec.height > limits.max_dimension)
    throw InputError(Kind::Invalid, field,
                     "'" + name + "' is " + size + ", over the limit of " + std::to_string(limits.max_dimension) +
                         " pixels per side");
  if (uint64_t(spec.width) * uint64_t(spec.height) > limits.max_pixels)
    throw InputError(Kind::Invalid, field,
                     "'" + name + "' is " + size + ", over the limit of " + std::to_string(limits.max_pixels) +
                         " pixels");
  if (spec.nchannels != 1 && spec.nchannels < 3)
    throw InputError(Kind::Invalid, field,
                     "'" + name + "' has " + std::to_string(spec.nchannels) +
                         " channels; expected RGB (3 or more) or one grey channel");

  const int nch = spec.nchannels == 1 ? 1 : 3;
  const size_t w = size_t(spec.width), h = size_t(spec.height), n = w * h;
  std::vector<float> px(n * size_t(nch));
  if (!in.read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, px.data()))
    throw InputError(Kind::Malformed, field, "cannot decode '" + name + "': " + hide_path(in.geterror(), path, name));

  // Integer formats hold display-encoded values when they say sRGB.
  const bool integer = spec.format.basetype == OIIO::TypeDesc::UINT8 || spec.format.basetype == OIIO::TypeDesc::UINT16;
  const bool srgb = integer && lower(spec.get_string_attribute("oiio:ColorSpace")) == "srgb";

  RgbImage img;
  img.width = spec.width;
  img.height = spec.height;
  img.rgb.resize(n * 3);
  for (size_t k = 0; k < n; ++k) {
    for (int c = 0; c < 3; ++c) {
      float v = px[k * size_t(nch) + size_t(nch == 1 ? 0 : c)];
      if (!(v >= 0.0f && v <= limits.max_value)) {  // also catches NaN
        const std::string what = std::isnan(v) ? "NaN" : std::isinf(v) ? "infinite" : number(v);
        throw InputError(Kind::Invalid, field,
                         "'" + name + "' texel (" + std::to_string(k % w) + ", " + std::to_string(k / w) + ") " +
                             (nch == 1 ? "grey" : channel_name(c)) + " is " + what +
                             "; radiance must be finite, >= 0 and at most " + number(limits.max_value));
      }
      if (srgb) v = srgb_to_linear(v);
      img.rgb[k * 3 + size_t(c)] = v;
    }
  }
  return img;
}

/// The OIIO format of bytes in memory, by magic number; null if neither.
const char* sniff(std::span<const uint8_t> b) {
  if (b.size() >= 4 && b[0] == 0x76 && b[1] == 0x2f && b[2] == 0x31 && b[3] == 0x01) return "openexr";
  if (b.size() >= 2 && b[0] == '#' && b[1] == '?') return "hdr";  // "#?RADIANCE" or "#?RGBE"
  return nullptr;
}

}  // namespace

RgbImage read_environment_image(const std::string& path, const std::string& field,
                                const EnvironmentImageLimits& limits, const std::string& shown) {
  const std::string name = shown.empty() ? path : shown;
  (void)check_input_file(path, field, "image file", kMaxEnvironmentFileBytes, name);
  try {
    auto in = OIIO::ImageInput::open(path);
    if (!in)
      throw InputError(Kind::Malformed, field,
                       "'" + name + "' is not a readable image: " + hide_path(OIIO::geterror(), path, name));
    RgbImage img = read_checked(*in, field, name, limits, path);
    in->close();
    return img;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // a reader's own exception must not escape as something else
    throw InputError(Kind::Malformed, field, "cannot read '" + name + "': " + hide_path(e.what(), path, name));
  }
}

RgbImage decode_environment_image(std::span<const uint8_t> bytes, const std::string& field,
                                  const EnvironmentImageLimits& limits) {
  const char* format = sniff(bytes);
  if (!format) throw InputError(Kind::Malformed, field, "not an OpenEXR or Radiance HDR image");
  const std::string name = std::string("embedded ") + (format[0] == 'o' ? "EXR" : "HDR");
  try {
    // By format, not by name: no fallback to other readers, and a reader that
    // cannot take the bytes from memory is never handed a file name to open.
    auto in = OIIO::ImageInput::create(format);
    if (!in || !in->supports("ioproxy"))
      throw InputError(Kind::Malformed, field, "this OpenImageIO cannot read " + name + " from memory");
    OIIO::Filesystem::IOMemReader mem(bytes.data(), bytes.size());
    OIIO::Filesystem::IOProxy* proxy = &mem;
    OIIO::ImageSpec config, spec;
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    if (!in->open(name, spec, config))
      throw InputError(Kind::Malformed, field, "cannot read " + name + ": " + in->geterror());
    RgbImage img = read_checked(*in, field, name, limits, {});
    in->close();
    return img;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(Kind::Malformed, field, std::string("cannot read ") + name + ": " + e.what());
  }
}

}  // namespace tessera

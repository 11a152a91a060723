#include "io/texture_decode.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

namespace tessera {
namespace {

/// glTF core allows PNG and JPEG only; the magic bytes decide, not a MIME
/// type or file name, so no other OIIO reader ever sees untrusted bytes.
const char* sniff(std::span<const uint8_t> b) {
  static const uint8_t png[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
  if (b.size() >= 8 && std::equal(png, png + 8, b.begin())) return "png";
  if (b.size() >= 3 && b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff) return "jpeg";
  return nullptr;
}

/// An image opened from memory: ImageInput::open reads the header only.
struct OpenImage {
  OIIO::Filesystem::IOMemReader mem;
  OIIO::Filesystem::IOProxy* proxy = &mem;
  std::unique_ptr<OIIO::ImageInput> in;
  explicit OpenImage(std::span<const uint8_t> b) : mem(const_cast<uint8_t*>(b.data()), b.size()) {}
};

/// Opens `bytes` and checks the header against `limits`; "" on success.
std::string open_checked(std::span<const uint8_t> bytes, const ImageLimits& limits, OpenImage& img) {
  const char* format = sniff(bytes);
  if (!format) return "not a PNG or JPEG image (glTF allows only these without extensions)";
  OIIO::ImageSpec config;
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &img.proxy);
  // glTF's alpha is straight (unassociated): keep the colour as stored.
  config.attribute("oiio:UnassociatedAlpha", 1);
  const std::string name = std::string("memory.") + format;
  img.in = OIIO::ImageInput::open(name, &config, img.proxy);
  if (!img.in) return "cannot decode: " + OIIO::geterror();
  const OIIO::ImageSpec& spec = img.in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) return "image has no pixels";
  if (spec.width > limits.max_dimension || spec.height > limits.max_dimension)
    return std::to_string(spec.width) + "x" + std::to_string(spec.height) + " exceeds the limit of " +
           std::to_string(limits.max_dimension) + " pixels per side";
  if (uint64_t(spec.width) * uint64_t(spec.height) > limits.max_pixels)
    return std::to_string(spec.width) + "x" + std::to_string(spec.height) + " exceeds the limit of " +
           std::to_string(limits.max_pixels) + " pixels";
  return {};
}

}  // namespace

std::string read_image_header(std::span<const uint8_t> bytes, const ImageLimits& limits, ImageHeader& out) {
  OpenImage img(bytes);
  if (std::string err = open_checked(bytes, limits, img); !err.empty()) return err;
  const OIIO::ImageSpec& spec = img.in->spec();
  out = {spec.width, spec.height, spec.nchannels};
  return {};
}

std::string decode_image(std::span<const uint8_t> bytes, const ImageLimits& limits, TextureImage& out,
                         std::string& note) {
  OpenImage img(bytes);
  if (std::string err = open_checked(bytes, limits, img); !err.empty()) return err;
  OIIO::ImageInput& in = *img.in;
  const OIIO::ImageSpec& spec = in.spec();
  if (spec.format.size() > 1) note += "channels of " + std::to_string(spec.format.size() * 8) + " bits quantised to 8; ";
  const int nch = std::min(spec.nchannels, 4);
  std::vector<uint8_t> px(size_t(spec.width) * size_t(spec.height) * size_t(nch));
  if (!in.read_image(0, 0, 0, nch, OIIO::TypeDesc::UINT8, px.data())) return "cannot decode: " + in.geterror();
  in.close();
  // Grey, grey+alpha, RGB and RGBA all become RGBA.
  out.width = spec.width;
  out.height = spec.height;
  out.rgba.resize(size_t(spec.width) * size_t(spec.height) * 4);
  const size_t n = size_t(spec.width) * size_t(spec.height);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* s = &px[i * size_t(nch)];
    uint8_t* d = &out.rgba[i * 4];
    switch (nch) {
      case 1: d[0] = d[1] = d[2] = s[0]; d[3] = 255; break;
      case 2: d[0] = d[1] = d[2] = s[0]; d[3] = s[1]; break;
      case 3: d[0] = s[0]; d[1] = s[1]; d[2] = s[2]; d[3] = 255; break;
      default: d[0] = s[0]; d[1] = s[1]; d[2] = s[2]; d[3] = s[3]; break;
    }
  }
  return {};
}

}  // namespace tessera

#include "io/exr_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <stdexcept>

namespace tessera {
namespace {

void check_planes(const RgbImage& img, std::span<const ChannelPlane> extra) {
  std::vector<std::string> names = {"R", "G", "B"};
  for (const ChannelPlane& p : extra) {
    if (p.name.empty()) throw std::invalid_argument("an extra EXR channel has no name");
    if (std::find(names.begin(), names.end(), p.name) != names.end())
      throw std::invalid_argument("EXR channel '" + p.name + "' is given twice");
    if (p.values.size() != size_t(img.width) * size_t(img.height))
      throw std::invalid_argument("EXR channel '" + p.name + "' has " + std::to_string(p.values.size()) +
                                  " values for a " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                                  " image");
    names.push_back(p.name);
  }
}

OIIO::ImageSpec make_spec(const RgbImage& img, const ExrOptions& opt, std::span<const ChannelPlane> extra) {
  check_planes(img, extra);
  OIIO::ImageSpec spec(img.width, img.height, 3 + int(extra.size()),
                       opt.half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"R", "G", "B"};
  for (const ChannelPlane& p : extra) {
    if (p.name == "A") spec.alpha_channel = int(spec.channelnames.size());
    if (p.name == "Z") spec.z_channel = int(spec.channelnames.size());
    spec.channelnames.push_back(p.name);
  }
  spec.attribute("compression", "zip");
  spec.attribute("oiio:ColorSpace", "Linear");
  if (opt.attributes.is_object()) {
    for (const auto& [k, v] : opt.attributes.items()) {
      const std::string name = "tessera:" + k;
      if (v.is_number()) {
        const double d = v.get<double>();
        spec.attribute(name, OIIO::TypeDesc::DOUBLE, &d);
      }
      else if (v.is_string()) spec.attribute(name, v.get<std::string>());
      else spec.attribute(name, v.dump());
    }
  }
  return spec;
}

// Without extra channels the RGB buffer is written as it is; with them, rows
// are interleaved a strip at a time so a big image is not copied whole.
bool write_pixels(OIIO::ImageOutput& out, const RgbImage& img, std::span<const ChannelPlane> extra) {
  if (extra.empty()) return out.write_image(OIIO::TypeDesc::FLOAT, img.rgb.data());
  const size_t w = size_t(img.width), nch = 3 + extra.size();
  constexpr int kStrip = 64;
  std::vector<float> strip(nch * w * kStrip);
  for (int y0 = 0; y0 < img.height; y0 += kStrip) {
    const int y1 = std::min(img.height, y0 + kStrip);
    for (int y = y0; y < y1; ++y) {
      for (size_t x = 0; x < w; ++x) {
        const size_t src = size_t(y) * w + x;
        float* dst = &strip[(size_t(y - y0) * w + x) * nch];
        for (int c = 0; c < 3; ++c) dst[c] = img.rgb[src * 3 + c];
        for (size_t e = 0; e < extra.size(); ++e) dst[3 + e] = extra[e].values[src];
      }
    }
    if (!out.write_scanlines(y0, y1, 0, OIIO::TypeDesc::FLOAT, strip.data())) return false;
  }
  return true;
}

void write(OIIO::ImageOutput& out, const std::string& name, const RgbImage& img, const OIIO::ImageSpec& spec,
           std::span<const ChannelPlane> extra, OIIO::Filesystem::IOProxy* proxy) {
  if (proxy) out.set_ioproxy(proxy);
  if (!out.open(name, spec)) throw std::runtime_error(name + ": cannot open for writing: " + out.geterror());
  if (!write_pixels(out, img, extra)) throw std::runtime_error(name + ": cannot write: " + out.geterror());
  if (!out.close()) throw std::runtime_error(name + ": cannot close: " + out.geterror());
}

RgbImage read(const std::string& name, OIIO::Filesystem::IOProxy* proxy) {
  OIIO::ImageSpec config;
  if (proxy) config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  auto in = OIIO::ImageInput::open(name, &config, proxy);
  if (!in) throw InputError(InputError::Kind::Malformed, name, "cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.nchannels < 3) throw InputError(InputError::Kind::Invalid, name, "expected at least 3 channels (RGB)");
  RgbImage img;
  img.width = spec.width;
  img.height = spec.height;
  img.rgb.resize(size_t(img.width) * size_t(img.height) * 3);
  if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, img.rgb.data()))
    throw InputError(InputError::Kind::Malformed, name, "cannot decode image: " + in->geterror());
  in->close();
  return img;
}

}  // namespace

void write_exr(const std::string& path, const RgbImage& img, const ExrOptions& opt,
               std::span<const ChannelPlane> extra) {
  const OIIO::ImageSpec spec = make_spec(img, opt, extra);
  auto out = OIIO::ImageOutput::create("openexr");
  if (!out) throw std::runtime_error("OpenImageIO has no OpenEXR writer: " + OIIO::geterror());
  write(*out, path, img, spec, extra, nullptr);
}

std::vector<uint8_t> encode_exr(const RgbImage& img, const ExrOptions& opt, std::span<const ChannelPlane> extra) {
  const OIIO::ImageSpec spec = make_spec(img, opt, extra);
  std::vector<unsigned char> buf;
  OIIO::Filesystem::IOVecOutput vec(buf);
  auto out = OIIO::ImageOutput::create("openexr");
  if (!out) throw std::runtime_error("OpenImageIO has no OpenEXR writer: " + OIIO::geterror());
  if (!out->supports("ioproxy")) throw std::runtime_error("this OpenImageIO's EXR writer cannot write to memory");
  write(*out, "memory.exr", img, spec, extra, &vec);
  return std::vector<uint8_t>(buf.begin(), buf.end());
}

RgbImage read_image(const std::string& path) { return read(path, nullptr); }

RgbImage decode_exr(const std::vector<uint8_t>& bytes) {
  OIIO::Filesystem::IOMemReader mem(bytes.data(), bytes.size());
  return read("memory.exr", &mem);
}

}  // namespace tessera

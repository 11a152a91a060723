#include "io/exr_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <stdexcept>

namespace tessera {
namespace {

OIIO::ImageSpec make_spec(const RgbImage& img, const ExrOptions& opt) {
  OIIO::ImageSpec spec(img.width, img.height, 3, opt.half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"R", "G", "B"};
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

void write(OIIO::ImageOutput& out, const std::string& name, const RgbImage& img, const OIIO::ImageSpec& spec,
           OIIO::Filesystem::IOProxy* proxy) {
  if (proxy) out.set_ioproxy(proxy);
  if (!out.open(name, spec)) throw std::runtime_error(name + ": cannot open for writing: " + out.geterror());
  if (!out.write_image(OIIO::TypeDesc::FLOAT, img.rgb.data()))
    throw std::runtime_error(name + ": cannot write: " + out.geterror());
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

void write_exr(const std::string& path, const RgbImage& img, const ExrOptions& opt) {
  auto out = OIIO::ImageOutput::create("openexr");
  if (!out) throw std::runtime_error("OpenImageIO has no OpenEXR writer: " + OIIO::geterror());
  write(*out, path, img, make_spec(img, opt), nullptr);
}

std::vector<uint8_t> encode_exr(const RgbImage& img, const ExrOptions& opt) {
  std::vector<unsigned char> buf;
  OIIO::Filesystem::IOVecOutput vec(buf);
  auto out = OIIO::ImageOutput::create("openexr");
  if (!out) throw std::runtime_error("OpenImageIO has no OpenEXR writer: " + OIIO::geterror());
  if (!out->supports("ioproxy")) throw std::runtime_error("this OpenImageIO's EXR writer cannot write to memory");
  write(*out, "memory.exr", img, make_spec(img, opt), &vec);
  return std::vector<uint8_t>(buf.begin(), buf.end());
}

RgbImage read_image(const std::string& path) { return read(path, nullptr); }

RgbImage decode_exr(const std::vector<uint8_t>& bytes) {
  OIIO::Filesystem::IOMemReader mem(bytes.data(), bytes.size());
  return read("memory.exr", &mem);
}

}  // namespace tessera

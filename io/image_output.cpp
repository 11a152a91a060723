#include "io/image_output.h"

#include "core/input_error.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iterator>
#include <stdexcept>

namespace tessera {
namespace {

std::string_view oiio_name(ImageFormat f) {
  for (const ImageFormatInfo& i : kImageFormats)
    if (i.format == f) return i.oiio_name;
  return {};
}

// PNG and JPEG: 8-bit display codes through one writer, to a file or (with
// `proxy`) to memory.
void write_display(const std::string& name, ImageFormat format, const RgbImage& img, const ImageOutputOptions& opt,
                   OIIO::Filesystem::IOProxy* proxy) {
  const std::vector<uint8_t> codes = display_rgb8(img, opt.display);
  auto out = OIIO::ImageOutput::create(std::string(oiio_name(format)));
  if (!out) throw std::runtime_error("OpenImageIO has no " + std::string(oiio_name(format)) + " writer: " + OIIO::geterror());
  OIIO::ImageSpec spec(img.width, img.height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  if (!opt.comment.empty()) spec.attribute("ImageDescription", opt.comment);
  if (format == ImageFormat::Jpeg)
    spec.attribute("Compression", "jpeg:" + std::to_string(std::clamp(opt.jpeg_quality, 1, 100)));
  if (proxy) out->set_ioproxy(proxy);
  if (!out->open(name, spec)) throw std::runtime_error(name + ": cannot open for writing: " + out->geterror());
  if (!out->write_image(OIIO::TypeDesc::UINT8, codes.data()))
    throw std::runtime_error(name + ": cannot write: " + out->geterror());
  if (!out->close()) throw std::runtime_error(name + ": cannot close: " + out->geterror());
}

}  // namespace

std::optional<ImageFormat> image_format_of(std::string_view path) {
  const size_t slash = path.find_last_of('/');
  const std::string_view file = slash == std::string_view::npos ? path : path.substr(slash + 1);
  const size_t dot = file.find_last_of('.');
  if (dot == std::string_view::npos || dot == 0) return std::nullopt;  // ".exr" alone is a hidden file, not an extension
  std::string ext(file.substr(dot));
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  for (const ImageFormatInfo& i : kImageFormats)
    if (i.extension == ext) return i.format;
  return std::nullopt;
}

std::string accepted_image_extensions() {
  std::string s;
  const size_t n = std::size(kImageFormats);
  for (size_t i = 0; i < n; ++i) {
    if (i) s += i + 1 == n ? " or " : ", ";
    s += kImageFormats[i].extension;
  }
  return s;
}

ImageFormat image_format_for(const std::string& path, const std::string& field) {
  if (const auto f = image_format_of(path)) return *f;
  const std::string file = std::filesystem::path(path).filename().string();
  const size_t dot = file.find_last_of('.');
  const std::string why = dot == std::string::npos || dot == 0 ? "no image extension"
                                                               : "unknown image extension '" + file.substr(dot) + "'";
  throw InputError(InputError::Kind::Invalid, field,
                   "'" + path + "': " + why + "; the extension picks the format: " + accepted_image_extensions());
}

void write_image(const std::string& path, ImageFormat format, const RgbImage& img, const ImageOutputOptions& opt,
                 std::span<const ChannelPlane> extra) {
  if (format == ImageFormat::Exr) return write_exr(path, img, opt.exr, extra);
  if (!extra.empty())
    throw std::invalid_argument(path + ": extra channels (" + extra.front().name + ", ...) need an EXR output");
  write_display(path, format, img, opt, nullptr);
}

std::vector<uint8_t> encode_png(const RgbImage& img, double exposure, Tonemap tonemap, const std::string& comment) {
  ImageOutputOptions opt;
  opt.display = {exposure, tonemap};
  opt.comment = comment;
  std::vector<unsigned char> buf;
  OIIO::Filesystem::IOVecOutput vec(buf);
  write_display("memory.png", ImageFormat::Png, img, opt, &vec);
  return std::vector<uint8_t>(buf.begin(), buf.end());
}

}  // namespace tessera

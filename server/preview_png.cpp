#include "server/preview_png.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <stdexcept>

namespace tessera::server {

uint8_t srgb8(float x) {
  if (!(x > 0.0f)) return 0;  // also NaN
  if (x >= 1.0f) return 255;
  const float v = x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
  return uint8_t(std::lround(v * 255.0f));
}

std::vector<uint8_t> encode_preview_png(const RgbImage& img) {
  std::vector<uint8_t> pixels(img.rgb.size());
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = srgb8(img.rgb[i]);
  std::vector<unsigned char> buf;
  OIIO::Filesystem::IOVecOutput vec(buf);
  auto out = OIIO::ImageOutput::create("png");
  if (!out) throw std::runtime_error("OpenImageIO has no PNG writer: " + OIIO::geterror());
  OIIO::ImageSpec spec(img.width, img.height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  out->set_ioproxy(&vec);
  if (!out->open("preview.png", spec) || !out->write_image(OIIO::TypeDesc::UINT8, pixels.data()) || !out->close())
    throw std::runtime_error("cannot encode the PNG preview: " + out->geterror());
  return std::vector<uint8_t>(buf.begin(), buf.end());
}

}  // namespace tessera::server

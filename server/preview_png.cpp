#include "server/preview_png.h"

#include "io/image_output.h"

namespace tessera::server {

std::vector<uint8_t> encode_preview_png(const RgbImage& img, const DisplayTransform& display) {
  return encode_png(img, display.exposure, display.tonemap);
}

}  // namespace tessera::server

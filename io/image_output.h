#pragma once
/// A render written as a file whose extension picks the format: OpenEXR
/// (linear float or half, the stats in the header, extra named channels) or
/// PNG / JPEG (8-bit sRGB after an exposure and a tone curve, for viewing).
/// Every other extension is refused, so a name never promises a format the
/// bytes do not have.
#include "core/image.h"
#include "io/exr_io.h"
#include "io/tonemap.h"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace tessera {

enum class ImageFormat { Exr, Png, Jpeg };

struct ImageFormatInfo {
  ImageFormat format;
  std::string_view extension;  ///< lower case, with the dot
  std::string_view oiio_name;  ///< OpenImageIO's writer
};

inline constexpr ImageFormatInfo kImageFormats[] = {
    {ImageFormat::Exr, ".exr", "openexr"},
    {ImageFormat::Png, ".png", "png"},
    {ImageFormat::Jpeg, ".jpg", "jpeg"},
    {ImageFormat::Jpeg, ".jpeg", "jpeg"},
};

/// The format named by the path's extension (case-insensitive), or none.
[[nodiscard]] std::optional<ImageFormat> image_format_of(std::string_view path);
/// The same, or InputError naming `field` and listing the accepted extensions.
[[nodiscard]] ImageFormat image_format_for(const std::string& path, const std::string& field);
/// ".exr, .png, .jpg or .jpeg", from kImageFormats.
[[nodiscard]] std::string accepted_image_extensions();
/// Only EXR holds float data and channels beyond R, G, B.
[[nodiscard]] constexpr bool holds_extra_channels(ImageFormat f) { return f == ImageFormat::Exr; }

struct ImageOutputOptions {
  ExrOptions exr;            ///< .exr: float or half, header attributes
  DisplayTransform display;  ///< .png, .jpg: exposure and tone curve
  std::string comment;       ///< .png, .jpg: a short text (the key stats), stored as the image description
  int jpeg_quality = 95;     ///< 1..100
};

/// Writes `img` to `path` as `format` (the format is given, not read from the
/// name, so a temporary name works). `extra` channels need an EXR:
/// std::invalid_argument otherwise. Throws std::runtime_error naming `path`
/// when the file cannot be written.
void write_image(const std::string& path, ImageFormat format, const RgbImage& img, const ImageOutputOptions& opt,
                 std::span<const ChannelPlane> extra = {});

/// A PNG in memory, the same bytes write_image gives a .png: for the server's
/// image/png answers.
[[nodiscard]] std::vector<uint8_t> encode_png(const RgbImage& img, double exposure = 0.0,
                                              Tonemap tonemap = Tonemap::Clamp, const std::string& comment = {});

}  // namespace tessera

#pragma once
/// OpenEXR output and input through OpenImageIO: linear RGB, float (or half)
/// channels, zip compression, with the stats and the effective config in the
/// header as string and double attributes (OIIO drops 64-bit integers, so
/// counts are stored as doubles). Extra named float channels (alpha, AOVs)
/// may follow R, G, B.
#include "core/image.h"
#include "core/input_error.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace tessera {

struct ExrOptions {
  bool half = false;
  nlohmann::json attributes;  ///< object: each key → "tessera:<key>" (numbers as double, the rest as JSON strings)
};

/// One extra EXR channel of the image's size: `name` as EXR spells it ("A",
/// "albedo.R", "N.X", "Z"), width * height values, row-major from the top.
/// Stored as float or half like R, G, B.
struct ChannelPlane {
  std::string name;
  std::vector<float> values;
};

/// Writes an EXR file: R, G, B, then the `extra` channels; throws
/// std::runtime_error naming the file on failure, std::invalid_argument for
/// a plane of the wrong size or a name that is empty, repeated, or R, G or B.
void write_exr(const std::string& path, const RgbImage& img, const ExrOptions& opt = {},
               std::span<const ChannelPlane> extra = {});
/// Writes an EXR into memory (OpenImageIO's IOVecOutput: no temporary file).
[[nodiscard]] std::vector<uint8_t> encode_exr(const RgbImage& img, const ExrOptions& opt = {},
                                              std::span<const ChannelPlane> extra = {});
/// Reads the first three channels of an image file; throws InputError naming the file.
[[nodiscard]] RgbImage read_image(const std::string& path);
/// Decodes an EXR from memory.
[[nodiscard]] RgbImage decode_exr(const std::vector<uint8_t>& bytes);

}  // namespace tessera

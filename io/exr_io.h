#pragma once
/// OpenEXR output and input through OpenImageIO: linear RGB, float (or half)
/// channels, zip compression, with the stats and the effective config in the
/// header as string and double attributes (OIIO drops 64-bit integers, so
/// counts are stored as doubles).
#include "core/image.h"
#include "core/input_error.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace tessera {

struct ExrOptions {
  bool half = false;
  nlohmann::json attributes;  ///< object: each key → "tessera:<key>" (numbers as double, the rest as JSON strings)
};

/// Writes an EXR file; throws std::runtime_error naming the file on failure.
void write_exr(const std::string& path, const RgbImage& img, const ExrOptions& opt = {});
/// Writes an EXR into memory (OpenImageIO's IOVecOutput: no temporary file).
[[nodiscard]] std::vector<uint8_t> encode_exr(const RgbImage& img, const ExrOptions& opt = {});
/// Reads the first three channels of an image file; throws InputError naming the file.
[[nodiscard]] RgbImage read_image(const std::string& path);
/// Decodes an EXR from memory.
[[nodiscard]] RgbImage decode_exr(const std::vector<uint8_t>& bytes);

}  // namespace tessera

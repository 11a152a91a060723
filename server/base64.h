#pragma once
/// Standard base64 (RFC 4648, with padding) for GLB bodies in and EXR bytes
/// out of JSON. Decoding is strict: any character outside the alphabet, bad
/// padding or a truncated group is an error.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tessera::server {

[[nodiscard]] std::string base64_encode(const uint8_t* data, size_t size);
/// nullopt when `text` is not valid base64.
[[nodiscard]] std::optional<std::vector<uint8_t>> base64_decode(std::string_view text);

}  // namespace tessera::server

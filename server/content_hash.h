#pragma once
/// SHA-256 of a byte string as 64 hex digits (OpenSSL's libcrypto): the key
/// request scenes are stored under, so a scene sent with a thousand jobs is
/// stored once.
#include <string>
#include <string_view>

namespace tessera::server {

[[nodiscard]] std::string sha256_hex(std::string_view bytes);

}  // namespace tessera::server

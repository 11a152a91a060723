#pragma once
/// JSON text from outside: parsed with nlohmann (insertion order kept, so a
/// sweep runs in the order it was written) under a nesting limit, because
/// deep nesting costs stack in whoever walks the tree later (tinygltf
/// converts glTF `extras` recursively).
#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace tessera::server {

using Json = nlohmann::ordered_json;

inline constexpr int kMaxJsonDepth = 64;

/// Parses `text` strictly (core/strict_json.h); ApiError 400
/// "malformed_json", "too_deep" or "duplicate_key", or 422 "invalid" for a
/// number out of range, naming `field` or the path below it.
[[nodiscard]] Json parse_json_body(std::string_view text, const std::string& field = "body",
                                   int max_depth = kMaxJsonDepth);

/// Checks only the nesting depth of JSON text another parser will read (a
/// GLB's JSON chunk); malformed text is left to that parser to report.
void check_json_depth(std::string_view text, const std::string& field, int max_depth = kMaxJsonDepth);

/// The JSON type's name for error messages ("string", "array", ...).
[[nodiscard]] std::string type_name(const Json& j);

}  // namespace tessera::server

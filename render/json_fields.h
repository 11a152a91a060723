#pragma once
/// Validating readers for the members of a config value that is a JSON
/// object (camera, environment): each throws InputError naming the member
/// ("config.camera.position[1]") and what was expected.
#include "core/input_error.h"
#include "core/math.h"

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>

namespace tessera::json_fields {

[[noreturn]] void bad(const std::string& field, const std::string& msg);
/// ", got <the value as JSON>", for the end of a message.
[[nodiscard]] std::string got(const nlohmann::json& v);
/// A finite number that float can hold too.
[[nodiscard]] double number(const nlohmann::json& v, const std::string& field);
[[nodiscard]] dvec3 vector3(const nlohmann::json& v, const std::string& field);
[[nodiscard]] bool boolean(const nlohmann::json& v, const std::string& field);
/// Rejects members outside `allowed`, naming every one of them.
void only_keys(const nlohmann::json& j, const std::string& field, std::initializer_list<const char*> allowed);

}  // namespace tessera::json_fields

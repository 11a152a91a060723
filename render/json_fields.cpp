#include "render/json_fields.h"

#include <cmath>
#include <limits>

namespace tessera::json_fields {

using nlohmann::json;

void bad(const std::string& field, const std::string& msg) { throw InputError(InputError::Kind::Invalid, field, msg); }

std::string got(const json& v) { return ", got " + v.dump(); }

double number(const json& v, const std::string& field) {
  if (!v.is_number()) bad(field, "expected a number" + got(v));
  const double d = v.get<double>();
  if (!std::isfinite(d) || std::abs(d) > double(std::numeric_limits<float>::max()))
    bad(field, "expected a finite number within float range" + got(v));
  return d;
}

dvec3 vector3(const json& v, const std::string& field) {
  if (!v.is_array() || v.size() != 3) bad(field, "expected [x, y, z]" + got(v));
  return dvec3(number(v[0], field + "[0]"), number(v[1], field + "[1]"), number(v[2], field + "[2]"));
}

bool boolean(const json& v, const std::string& field) {
  if (!v.is_boolean()) bad(field, "expected true or false" + got(v));
  return v.get<bool>();
}

void only_keys(const json& j, const std::string& field, std::initializer_list<const char*> allowed) {
  std::string unknown, list;
  for (const char* k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
  std::string first;
  for (const auto& [k, v] : j.items()) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (ok) continue;
    if (first.empty()) first = k;
    unknown += (unknown.empty() ? "'" : ", '") + k + "'";
  }
  if (!first.empty()) bad(field + "." + first, "unknown key " + unknown + " (allowed here: " + list + ")");
}

}  // namespace tessera::json_fields

#include "render/adaptive_spec.h"

#include "core/input_error.h"

#include <cmath>

namespace tessera {
namespace {

[[noreturn]] void bad(const std::string& field, const nlohmann::json& v, const std::string& expected) {
  throw InputError(InputError::Kind::Invalid, field, "expected " + expected + ", got " + v.dump());
}

uint64_t spp_count(const std::string& field, const nlohmann::json& v) {
  constexpr uint64_t kMax = uint64_t(1) << 24;
  if (!v.is_number_unsigned() || v.get<uint64_t>() < 2 || v.get<uint64_t>() > kMax)
    bad(field, v, "an integer in [2, 16777216]");
  return v.get<uint64_t>();
}

}  // namespace

AdaptiveSpec parse_adaptive_spec(const nlohmann::json& j, const std::string& field) {
  AdaptiveSpec a;
  if (j.is_null() || (j.is_boolean() && !j.get<bool>())) return a;
  const std::string form = R"(null, false or {"threshold": t > 0, "min_spp": m, "max_spp": M})";
  if (!j.is_object()) bad(field, j, form);
  bool has_threshold = false;
  for (const auto& [k, v] : j.items()) {
    const std::string f = field + "." + k;
    if (k == "threshold") {
      if (!v.is_number() || !std::isfinite(v.get<double>()) || !(v.get<double>() > 0.0))
        bad(f, v, "a finite number > 0 (the relative standard error at which a pixel stops, e.g. 0.02)");
      a.threshold = v.get<double>();
      has_threshold = true;
    } else if (k == "min_spp") {
      a.min_spp = spp_count(f, v);
    } else if (k == "max_spp") {
      a.max_spp = spp_count(f, v);
    } else {
      throw InputError(InputError::Kind::Invalid, f, "unknown key (allowed: threshold, min_spp, max_spp)");
    }
  }
  if (!has_threshold) throw InputError(InputError::Kind::Invalid, field + ".threshold", "required when adaptive is on");
  if (a.max_spp < a.min_spp)
    throw InputError(InputError::Kind::Invalid, field + ".max_spp",
                     "expected at least min_spp (" + std::to_string(a.min_spp) + "), got " + std::to_string(a.max_spp));
  return a;
}

nlohmann::json adaptive_spec_to_json(const AdaptiveSpec& a) {
  if (!a.enabled()) return nullptr;
  return {{"threshold", a.threshold}, {"min_spp", a.min_spp}, {"max_spp", a.max_spp}};
}

}  // namespace tessera

#include "server/api_error.h"

#include "io/scene_budget.h"

namespace tessera::server {

nlohmann::json error_body(int, const std::string& code, const std::string& message, const std::string& field) {
  nlohmann::json e = {{"code", code}, {"message", message}};
  e["field"] = field.empty() ? nlohmann::json(nullptr) : nlohmann::json(field);
  return {{"error", e}};
}

nlohmann::json ApiError::to_json() const { return error_body(status_, code_, what(), field_); }

ApiError to_api_error(const InputError& e, const std::string& field_prefix) {
  std::string field = e.field();
  if (!field_prefix.empty()) field = field.empty() ? field_prefix : field_prefix + "." + field;
  if (dynamic_cast<const OverBudgetError*>(&e)) return ApiError(422, "over_budget", e.what(), field);
  switch (e.kind()) {
    case InputError::Kind::Malformed: return ApiError(400, "malformed", e.what(), field);
    case InputError::Kind::Invalid: return ApiError(422, "invalid", e.what(), field);
    case InputError::Kind::NotFound: return ApiError(404, "not_found", e.what(), field);
    case InputError::Kind::Forbidden: return ApiError(403, "forbidden", e.what(), field);
  }
  return ApiError(422, "invalid", e.what(), field);
}

std::string dump_compact(const nlohmann::json& j) {
  return j.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
}

}  // namespace tessera::server

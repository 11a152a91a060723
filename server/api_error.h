#pragma once
/// An error the API answers with: an HTTP status and the JSON body
/// {"error": {"code", "message", "field"}}. Bad outside input always becomes
/// one of these (4xx), never a 500.
#include "core/input_error.h"

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>

namespace tessera::server {

class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string code, const std::string& message, std::string field = {})
      : std::runtime_error(message), status_(status), code_(std::move(code)), field_(std::move(field)) {}
  [[nodiscard]] int status() const { return status_; }
  [[nodiscard]] const std::string& code() const { return code_; }
  [[nodiscard]] const std::string& field() const { return field_; }
  [[nodiscard]] nlohmann::json to_json() const;

 private:
  int status_;
  std::string code_;
  std::string field_;
};

/// Malformed → 400, Invalid → 422, NotFound → 404, Forbidden → 403,
/// OverBudgetError (io/scene_budget.h) → 422 "over_budget".
/// `field_prefix` places a loader's field inside the request ("scene").
[[nodiscard]] ApiError to_api_error(const InputError& e, const std::string& field_prefix = {});

/// The error body for a status cpp-httplib produced itself (413, 400, 404 ...).
[[nodiscard]] nlohmann::json error_body(int status, const std::string& code, const std::string& message,
                                        const std::string& field = {});

/// Compact JSON for bodies and headers: ASCII only, invalid UTF-8 replaced,
/// so no input can make an answer fail to serialise.
[[nodiscard]] std::string dump_compact(const nlohmann::json& j);

}  // namespace tessera::server

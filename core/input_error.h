#pragma once
/// The error every validator in core throws for bad outside input: it names
/// the field or file, the offending value, and what was expected, so the CLI
/// prints one line and the server answers a 4xx with the field.
#include <stdexcept>
#include <string>

namespace tessera {

class InputError : public std::runtime_error {
 public:
  enum class Kind { Malformed, Invalid, NotFound, Forbidden };
  InputError(Kind kind, std::string field, const std::string& message)
      : std::runtime_error(field.empty() ? message : field + ": " + message), kind_(kind), field_(std::move(field)) {}
  [[nodiscard]] Kind kind() const { return kind_; }
  [[nodiscard]] const std::string& field() const { return field_; }

 private:
  Kind kind_;
  std::string field_;
};

}  // namespace tessera

#pragma once
/// JSON from outside, read strictly. RFC 8259 leaves open which value of a
/// key named twice counts (nlohmann keeps the last, silently), so a
/// duplicate key is refused; so is a number no double holds (1e400), and
/// nesting deeper than a limit, because deep nesting costs stack in whoever
/// walks the tree later. Every problem names where it is ("jobs[1].b").
#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace tessera {

inline constexpr int kMaxJsonDepth = 64;

struct JsonProblem {
  enum class Kind { None, TooDeep, DuplicateKey, NumberOverflow, Malformed };
  Kind kind = Kind::None;
  /// Where: "config.width", "jobs[1].b", "[1]"; "" for the document itself.
  /// For a duplicate key it ends in that key.
  std::string path;
  std::string message;  ///< what is wrong, without the path
  std::string value;    ///< NumberOverflow: the number as written
  [[nodiscard]] bool ok() const { return kind == Kind::None; }
};

/// Parses `text` into `out` (nlohmann::json or nlohmann::ordered_json) and
/// returns the first problem; `out` is unspecified when there is one.
template <class Json>
[[nodiscard]] JsonProblem parse_strict_json(std::string_view text, Json& out, int max_depth = kMaxJsonDepth);
extern template JsonProblem parse_strict_json(std::string_view, nlohmann::json&, int);
extern template JsonProblem parse_strict_json(std::string_view, nlohmann::ordered_json&, int);

/// The same checks without building the document, for text that another
/// parser reads afterwards (a glTF file, which tinygltf parses).
[[nodiscard]] JsonProblem check_strict_json(std::string_view text, int max_depth = kMaxJsonDepth);

/// One line for a file's error: `duplicate key "nodes[3].mesh"`,
/// `number 1e400 out of range at "clamp" (it must fit a double)`, `invalid JSON: …`.
[[nodiscard]] std::string describe_json_problem(const JsonProblem& p);

}  // namespace tessera

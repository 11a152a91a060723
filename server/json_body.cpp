#include "server/json_body.h"

#include "core/strict_json.h"
#include "server/api_error.h"

namespace tessera::server {
namespace {

/// A SAX consumer that keeps nothing and only tracks nesting.
struct DepthSax {
  int depth = 0;
  int max_depth;
  bool too_deep = false;
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  bool push() {
    if (++depth > max_depth) too_deep = true;
    return !too_deep;
  }
  bool null() { return true; }
  bool boolean(bool) { return true; }
  bool number_integer(number_integer_t) { return true; }
  bool number_unsigned(number_unsigned_t) { return true; }
  bool number_float(number_float_t, const string_t&) { return true; }
  bool string(string_t&) { return true; }
  bool binary(binary_t&) { return true; }
  bool start_object(std::size_t) { return push(); }
  bool key(string_t&) { return true; }
  bool end_object() { --depth; return true; }
  bool start_array(std::size_t) { return push(); }
  bool end_array() { --depth; return true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) { return false; }
};

std::string too_deep_message(int max_depth) {
  return "JSON nested deeper than " + std::to_string(max_depth) + " levels";
}

}  // namespace

Json parse_json_body(std::string_view text, const std::string& field, int max_depth) {
  Json root;
  const JsonProblem p = parse_strict_json(text, root, max_depth);
  if (p.ok()) return root;
  // Body keys are named as the API documents them: "body" itself is left out.
  const std::string where = p.path.empty() ? field
                            : p.path[0] == '[' ? field + p.path
                            : field == "body"  ? p.path
                                               : field + "." + p.path;
  switch (p.kind) {
    case JsonProblem::Kind::TooDeep: throw ApiError(400, "too_deep", field + ": " + p.message, field);
    case JsonProblem::Kind::DuplicateKey: throw ApiError(400, "duplicate_key", where + ": " + p.message, where);
    case JsonProblem::Kind::NumberOverflow: throw ApiError(422, "invalid", where + ": " + p.message, where);
    case JsonProblem::Kind::Malformed:
    case JsonProblem::Kind::None: break;
  }
  throw ApiError(400, "malformed_json", field + ": invalid JSON: " + p.message, field);
}

void check_json_depth(std::string_view text, const std::string& field, int max_depth) {
  DepthSax sax;
  sax.max_depth = max_depth;
  (void)Json::sax_parse(text, &sax, nlohmann::detail::input_format_t::json, false);
  if (sax.too_deep) throw ApiError(400, "too_deep", field + ": " + too_deep_message(max_depth), field);
}

std::string type_name(const Json& j) { return j.type_name(); }

}  // namespace tessera::server

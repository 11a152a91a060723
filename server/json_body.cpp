#include "server/json_body.h"

#include "server/api_error.h"

#include <set>
#include <vector>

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

/// The DOM builder plus what strict parsing needs: the path of the value
/// being read (for error fields), each object's keys so far (duplicates are
/// refused: which one a parser keeps is not defined by RFC 8259), and the
/// nesting depth.
class StrictSax : public nlohmann::detail::json_sax_dom_parser<Json> {
  using Base = nlohmann::detail::json_sax_dom_parser<Json>;

 public:
  enum class Error { None, TooDeep, DuplicateKey, NumberOverflow, Malformed };

  StrictSax(Json& root, int max_depth) : Base(root, false), max_depth_(max_depth) {}

  bool null() { return value() && Base::null(); }
  bool boolean(bool v) { return value() && Base::boolean(v); }
  bool number_integer(number_integer_t v) { return value() && Base::number_integer(v); }
  bool number_unsigned(number_unsigned_t v) { return value() && Base::number_unsigned(v); }
  bool number_float(number_float_t v, const string_t& s) { return value() && Base::number_float(v, s); }
  bool string(string_t& v) { return value() && Base::string(v); }
  bool binary(binary_t& v) { return value() && Base::binary(v); }
  bool start_object(std::size_t n) { return value() && push(true) && Base::start_object(n); }
  bool end_object() {
    frames_.pop_back();
    return Base::end_object();
  }
  bool start_array(std::size_t n) { return value() && push(false) && Base::start_array(n); }
  bool end_array() {
    frames_.pop_back();
    return Base::end_array();
  }
  bool key(string_t& k) {
    Frame& f = frames_.back();
    f.key = k;
    if (!f.keys.insert(k).second) return fail(Error::DuplicateKey, "duplicate key: an object must name each key once");
    return Base::key(k);
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    // 406: a number too large for a double (1e400), which would otherwise be a 500.
    if (e.id == 406) {
      value();  // the lexer refused the number before its value event: count it
      return fail(Error::NumberOverflow, "number out of range (it must fit a double)");
    }
    if (error_ == Error::None) {
      error_ = Error::Malformed;
      message_ = e.what();
    }
    return false;
  }

  [[nodiscard]] Error error() const { return error_; }
  [[nodiscard]] const std::string& message() const { return message_; }
  /// "config.spp[1]": where the error is, below `field` ("body" itself is
  /// left out of the name: body keys are named as the API documents them).
  [[nodiscard]] std::string path(const std::string& field) const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.object) {
        if (!f.key.empty() || !f.keys.empty()) p += (p.empty() ? "" : ".") + f.key;
      } else if (f.index >= 0) {
        p += "[" + std::to_string(f.index) + "]";
      }
    }
    if (p.empty()) return field;
    if (p[0] == '[') return field + p;
    return field == "body" ? p : field + "." + p;
  }

 private:
  struct Frame {
    bool object = false;
    std::set<std::string> keys;
    std::string key;
    long index = -1;
  };

  /// Every value in an array moves its index on.
  bool value() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
    return true;
  }
  bool push(bool object) {
    if (int(frames_.size()) >= max_depth_) return fail(Error::TooDeep, too_deep_message(max_depth_));
    frames_.push_back({object, {}, {}, -1});
    return true;
  }
  bool fail(Error e, std::string message) {
    error_ = e;
    message_ = std::move(message);
    return false;
  }

  int max_depth_;
  std::vector<Frame> frames_;
  Error error_ = Error::None;
  std::string message_;
};

}  // namespace

Json parse_json_body(std::string_view text, const std::string& field, int max_depth) {
  Json root;
  StrictSax sax(root, max_depth);
  const bool ok = Json::sax_parse(text, &sax, nlohmann::detail::input_format_t::json, true);
  if (ok && sax.error() == StrictSax::Error::None) return root;
  const std::string where = sax.path(field);
  switch (sax.error()) {
    case StrictSax::Error::TooDeep: throw ApiError(400, "too_deep", field + ": " + sax.message(), field);
    case StrictSax::Error::DuplicateKey: throw ApiError(400, "duplicate_key", where + ": " + sax.message(), where);
    case StrictSax::Error::NumberOverflow: throw ApiError(422, "invalid", where + ": " + sax.message(), where);
    case StrictSax::Error::Malformed:
    case StrictSax::Error::None: break;
  }
  throw ApiError(400, "malformed_json", field + ": invalid JSON: " + sax.message(), field);
}

void check_json_depth(std::string_view text, const std::string& field, int max_depth) {
  DepthSax sax;
  sax.max_depth = max_depth;
  (void)Json::sax_parse(text, &sax, nlohmann::detail::input_format_t::json, false);
  if (sax.too_deep) throw ApiError(400, "too_deep", field + ": " + too_deep_message(max_depth), field);
}

std::string type_name(const Json& j) { return j.type_name(); }

}  // namespace tessera::server

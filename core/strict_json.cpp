#include "core/strict_json.h"

#include <set>
#include <utility>
#include <vector>

namespace tessera {
namespace {

using Kind = JsonProblem::Kind;

/// Where the parser is (the path to the current value), each open object's
/// keys so far, and the first problem. The SAX consumers below call it on
/// every event.
class StrictTracker {
 public:
  explicit StrictTracker(int max_depth) : max_depth_(max_depth) {}

  /// Before every value: a value in an array moves its index on.
  bool value() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
    return true;
  }
  bool open(bool object) {
    value();
    if (int(frames_.size()) >= max_depth_)
      return fail(Kind::TooDeep, "JSON nested deeper than " + std::to_string(max_depth_) + " levels");
    frames_.push_back({object, {}, {}, -1});
    return true;
  }
  void close() { frames_.pop_back(); }
  bool key(const std::string& k) {
    Frame& f = frames_.back();
    f.key = k;
    if (!f.keys.insert(k).second) return fail(Kind::DuplicateKey, "duplicate key: an object must name each key once");
    return true;
  }
  bool parse_error(const std::string& token, const nlohmann::detail::exception& e) {
    // 406: a number too large for a double, refused by the lexer before its
    // value event, so it is counted here.
    if (e.id == 406) {
      value();
      problem_.value = token;
      return fail(Kind::NumberOverflow, "number " + token + " out of range (it must fit a double)");
    }
    if (problem_.ok()) {
      problem_.kind = Kind::Malformed;
      problem_.message = e.what();
    }
    return false;
  }

  [[nodiscard]] JsonProblem problem() const { return problem_; }

 private:
  struct Frame {
    bool object = false;
    std::set<std::string> keys;
    std::string key;
    long index = -1;
  };

  [[nodiscard]] std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.object) {
        if (!f.key.empty() || !f.keys.empty()) p += (p.empty() ? "" : ".") + f.key;
      } else if (f.index >= 0) {
        p += "[" + std::to_string(f.index) + "]";
      }
    }
    return p;
  }
  bool fail(Kind kind, std::string message) {
    problem_.kind = kind;
    problem_.path = path();
    problem_.message = std::move(message);
    return false;
  }

  int max_depth_;
  std::vector<Frame> frames_;
  JsonProblem problem_;
};

/// nlohmann's DOM builder with the tracker in front of it.
template <class Json>
class StrictDomSax : public nlohmann::detail::json_sax_dom_parser<Json> {
  using Base = nlohmann::detail::json_sax_dom_parser<Json>;

 public:
  using typename Base::binary_t;
  using typename Base::number_float_t;
  using typename Base::number_integer_t;
  using typename Base::number_unsigned_t;
  using typename Base::string_t;

  StrictDomSax(Json& root, int max_depth) : Base(root, false), t(max_depth) {}

  bool null() { return t.value() && Base::null(); }
  bool boolean(bool v) { return t.value() && Base::boolean(v); }
  bool number_integer(number_integer_t v) { return t.value() && Base::number_integer(v); }
  bool number_unsigned(number_unsigned_t v) { return t.value() && Base::number_unsigned(v); }
  bool number_float(number_float_t v, const string_t& s) { return t.value() && Base::number_float(v, s); }
  bool string(string_t& v) { return t.value() && Base::string(v); }
  bool binary(binary_t& v) { return t.value() && Base::binary(v); }
  bool start_object(std::size_t n) { return t.open(true) && Base::start_object(n); }
  bool end_object() {
    t.close();
    return Base::end_object();
  }
  bool start_array(std::size_t n) { return t.open(false) && Base::start_array(n); }
  bool end_array() {
    t.close();
    return Base::end_array();
  }
  bool key(string_t& k) { return t.key(k) && Base::key(k); }
  bool parse_error(std::size_t, const std::string& token, const nlohmann::detail::exception& e) {
    return t.parse_error(token, e);
  }

  StrictTracker t;
};

/// The tracker alone: the checks without a document.
struct CheckSax {
  using Json = nlohmann::json;
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  bool null() { return t.value(); }
  bool boolean(bool) { return t.value(); }
  bool number_integer(number_integer_t) { return t.value(); }
  bool number_unsigned(number_unsigned_t) { return t.value(); }
  bool number_float(number_float_t, const string_t&) { return t.value(); }
  bool string(string_t&) { return t.value(); }
  bool binary(binary_t&) { return t.value(); }
  bool start_object(std::size_t) { return t.open(true); }
  bool end_object() {
    t.close();
    return true;
  }
  bool start_array(std::size_t) { return t.open(false); }
  bool end_array() {
    t.close();
    return true;
  }
  bool key(string_t& k) { return t.key(k); }
  bool parse_error(std::size_t, const std::string& token, const nlohmann::detail::exception& e) {
    return t.parse_error(token, e);
  }

  StrictTracker t;
};

}  // namespace

template <class Json>
JsonProblem parse_strict_json(std::string_view text, Json& out, int max_depth) {
  StrictDomSax<Json> sax(out, max_depth);
  const bool ok = Json::sax_parse(text, &sax, nlohmann::detail::input_format_t::json, true);
  JsonProblem p = sax.t.problem();
  if (!ok && p.ok()) p = {Kind::Malformed, {}, "the parser stopped", {}};
  return p;
}

template JsonProblem parse_strict_json(std::string_view, nlohmann::json&, int);
template JsonProblem parse_strict_json(std::string_view, nlohmann::ordered_json&, int);

JsonProblem check_strict_json(std::string_view text, int max_depth) {
  CheckSax sax{StrictTracker(max_depth)};
  const bool ok = nlohmann::json::sax_parse(text, &sax, nlohmann::detail::input_format_t::json, true);
  JsonProblem p = sax.t.problem();
  if (!ok && p.ok()) p = {Kind::Malformed, {}, "the parser stopped", {}};
  return p;
}

std::string describe_json_problem(const JsonProblem& p) {
  const std::string at = p.path.empty() ? "" : " \"" + p.path + "\"";
  switch (p.kind) {
    case Kind::None: return "valid JSON";
    case Kind::DuplicateKey: return "duplicate key" + at + " (an object must name each key once)";
    case Kind::NumberOverflow:
      return "number " + p.value + " out of range" + (at.empty() ? "" : " at" + at) + " (it must fit a double)";
    case Kind::TooDeep: return p.message;
    case Kind::Malformed: break;
  }
  return "invalid JSON: " + p.message;
}

}  // namespace tessera

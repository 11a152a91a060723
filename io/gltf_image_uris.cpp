#include "io/gltf_image_uris.h"

#include <nlohmann/json.hpp>

#include <cstring>

namespace tessera::gltf {
namespace {

/// Collects the strings at document.images[*].uri and ignores everything else.
class ImageUriScan : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::vector<std::string> uris;

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool string(string_t& s) override {
    if (depth_ == 3 && images_ && key_ == "uri" && s.rfind("data:", 0) != 0) uris.push_back(s);
    return value();
  }
  bool start_object(std::size_t) override {
    ++depth_;
    return true;
  }
  bool end_object() override {
    --depth_;
    return value();
  }
  bool start_array(std::size_t) override {
    // Depth 1 is the document object; its "images" array opens depth 2.
    if (depth_ == 1 && key_ == "images") images_ = true;
    ++depth_;
    return true;
  }
  bool end_array() override {
    --depth_;
    if (depth_ == 1) images_ = false;
    return value();
  }
  bool key(string_t& k) override {
    key_ = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  static bool value() { return true; }
  int depth_ = 0;
  bool images_ = false;
  std::string key_;
};

uint32_t u32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;  // GLB is little-endian, as is every machine Tessera builds for
}

}  // namespace

std::vector<std::string> external_image_uris(std::span<const uint8_t> bytes) {
  std::span<const uint8_t> json = bytes;
  if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
    // GLB: 12-byte header, then the JSON chunk (length, type, data).
    if (bytes.size() < 20 || u32(bytes.data() + 16) != 0x4E4F534Au) return {};
    const uint64_t len = u32(bytes.data() + 12);
    if (20 + len > bytes.size()) return {};
    json = bytes.subspan(20, size_t(len));
  }
  ImageUriScan scan;
  if (!nlohmann::json::sax_parse(json.begin(), json.end(), &scan, nlohmann::json::input_format_t::json, false))
    return {};
  return scan.uris;
}

std::string uri_decode(const std::string& uri) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return 0;
  };
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      out += ' ';
    } else if (uri[i] == '%' && i + 2 < uri.size()) {
      out += char((hex(uri[i + 1]) << 4) | hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

}  // namespace tessera::gltf

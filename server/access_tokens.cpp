#include "server/access_tokens.h"

#include "core/input_error.h"
#include "core/input_file.h"

#include <openssl/crypto.h>

#include <algorithm>
#include <cctype>

namespace tessera::server {
namespace {

constexpr size_t kMinTokenLength = 16, kMaxTokenLength = 256;
constexpr uint64_t kMaxFileBytes = 1 << 20;

bool token_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
         std::string_view("-._~+/=").find(c) != std::string_view::npos;
}

bool name_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.';
}

std::string_view trim(std::string_view s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string_view::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

}  // namespace

AccessTokens AccessTokens::load(const std::string& path) {
  return parse(read_input_file(path, path, "token file", kMaxFileBytes), path);
}

AccessTokens AccessTokens::parse(std::string_view text, const std::string& source) {
  AccessTokens t;
  size_t line_no = 0;
  for (size_t pos = 0; pos <= text.size();) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    const std::string where = source + ":" + std::to_string(line_no);
    const size_t gap = line.find_first_of(" \t");
    const std::string_view token = line.substr(0, gap);
    const std::string_view name = gap == std::string_view::npos ? std::string_view() : trim(line.substr(gap));
    if (token.size() < kMinTokenLength || token.size() > kMaxTokenLength)
      throw InputError(InputError::Kind::Invalid, where,
                       "a token has 16 to 256 characters, this one " + std::to_string(token.size()));
    for (char c : token)
      if (!token_char(c))
        throw InputError(InputError::Kind::Invalid, where, "a token is made of A-Z a-z 0-9 - . _ ~ + / = only");
    if (name.size() > 64) throw InputError(InputError::Kind::Invalid, where, "a token's name has at most 64 characters");
    for (char c : name)
      if (!name_char(c))
        throw InputError(InputError::Kind::Invalid, where, "a token's name is made of A-Z a-z 0-9 - _ . only");
    for (const Entry& e : t.entries_)
      if (e.token == token) throw InputError(InputError::Kind::Invalid, where, "the same token is listed twice");
    t.entries_.push_back({std::string(token), name.empty() ? "token" + std::to_string(t.entries_.size() + 1) : std::string(name)});
  }
  if (t.entries_.empty()) throw InputError(InputError::Kind::Invalid, source, "the token file lists no token");
  return t;
}

std::optional<std::string> AccessTokens::match(std::string_view presented) const {
  std::optional<std::string> found;
  for (const Entry& e : entries_)
    if (e.token.size() == presented.size() && CRYPTO_memcmp(e.token.data(), presented.data(), presented.size()) == 0)
      found = e.name;
  return found;
}

std::string_view bearer_token(std::string_view authorization) {
  const std::string_view a = trim(authorization);
  if (a.size() < 7) return {};
  // The scheme is case-insensitive (RFC 9110 11.1).
  for (size_t i = 0; i < 6; ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != "bearer"[i]) return {};
  if (a[6] != ' ') return {};
  return trim(a.substr(7));
}

std::string_view cookie_value(std::string_view header, std::string_view name) {
  for (size_t pos = 0; pos < header.size();) {
    const size_t end = std::min(header.find(';', pos), header.size());
    const std::string_view pair = trim(header.substr(pos, end - pos));
    pos = end + 1;
    const size_t eq = pair.find('=');
    if (eq != std::string_view::npos && trim(pair.substr(0, eq)) == name) return trim(pair.substr(eq + 1));
  }
  return {};
}

}  // namespace tessera::server

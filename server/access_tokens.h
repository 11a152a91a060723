#pragma once
/// The bearer tokens that open the API, read from `tessera serve
/// --token-file FILE`: one per line, "TOKEN" or "TOKEN NAME" (the name is
/// what logs and metrics show, never the token); blank lines and lines
/// starting with '#' are skipped. A token is 16 to 256 characters of
/// RFC 6750's token alphabet, so it cannot be guessed from a short list and
/// travels unescaped in a header or a cookie.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tessera::server {

class AccessTokens {
 public:
  AccessTokens() = default;
  /// Throws InputError naming the file (and line) when it cannot be read,
  /// holds no token, or a line is not a token and an optional name.
  [[nodiscard]] static AccessTokens load(const std::string& path);
  /// From text already read; `source` names it in errors.
  [[nodiscard]] static AccessTokens parse(std::string_view text, const std::string& source);

  [[nodiscard]] bool empty() const { return entries_.empty(); }
  [[nodiscard]] size_t size() const { return entries_.size(); }
  /// The name of the token `presented` is, or nullopt. Compares every
  /// token in time independent of where they differ.
  [[nodiscard]] std::optional<std::string> match(std::string_view presented) const;

 private:
  struct Entry {
    std::string token;
    std::string name;
  };
  std::vector<Entry> entries_;
};

/// The token of an "Authorization: Bearer TOKEN" header value, or "".
[[nodiscard]] std::string_view bearer_token(std::string_view authorization);
/// The value of cookie `name` in a Cookie header, or "".
[[nodiscard]] std::string_view cookie_value(std::string_view cookie_header, std::string_view name);

}  // namespace tessera::server

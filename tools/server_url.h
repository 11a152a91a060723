#pragma once
/// Which server the client commands talk to: --server URL, else the
/// environment's TESSERA_SERVER, else the address `tessera serve` listens on
/// by default.
#include <string>

namespace tessera::cli {

inline constexpr const char* kDefaultServer = "http://127.0.0.1:8080";

struct ServerUrl {
  std::string scheme;  ///< "http" or "https"
  std::string host;    ///< without the brackets of an IPv6 address
  int port = 0;
  /// scheme://host:port, as cpp-httplib's client takes it.
  [[nodiscard]] std::string text() const;
};

/// "http://HOST[:PORT]" or "https://…", a trailing "/" allowed; no path, since
/// the API lives at the root. UsageError naming `source` otherwise.
[[nodiscard]] ServerUrl parse_server_url(const std::string& text, const std::string& source);

/// `flag` when given, else $TESSERA_SERVER, else kDefaultServer, parsed.
[[nodiscard]] ServerUrl choose_server(const std::string& flag);

}  // namespace tessera::cli

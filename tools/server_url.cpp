#include "tools/server_url.h"

#include "tools/cli_common.h"

#include <cstdlib>
#include <regex>

namespace tessera::cli {

std::string ServerUrl::text() const {
  const bool v6 = host.find(':') != std::string::npos;
  return scheme + "://" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

ServerUrl parse_server_url(const std::string& text, const std::string& source) {
  static const std::regex form(R"(^(https?)://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9.-]+)(:([0-9]{1,5}))?/?$)");
  std::smatch m;
  if (!std::regex_match(text, m, form))
    throw UsageError(source + " expects http://HOST[:PORT] (no path), got '" + text + "'");
  ServerUrl url;
  url.scheme = m[1];
  url.host = m[2];
  if (url.host.front() == '[') url.host = url.host.substr(1, url.host.size() - 2);
  url.port = m[4].matched ? std::stoi(m[4]) : (url.scheme == "https" ? 443 : 80);
  if (url.port < 1 || url.port > 65535) throw UsageError(source + ": port " + std::string(m[4]) + " is not in [1, 65535]");
  return url;
}

ServerUrl choose_server(const std::string& flag) {
  if (!flag.empty()) return parse_server_url(flag, "--server");
  if (const char* env = std::getenv("TESSERA_SERVER"); env && *env) return parse_server_url(env, "TESSERA_SERVER");
  return parse_server_url(kDefaultServer, "the default server");
}

}  // namespace tessera::cli

#pragma once
/// The web page's files (server/web/), compiled into the server: the table
/// generated from that folder at build time (embed_web_assets.cmake) is the
/// one list of them and of the paths they are served at.
#include <span>
#include <string_view>

namespace tessera::server {

struct WebAsset {
  std::string_view path;          ///< "/" for index.html, "/ui/NAME" for the others
  std::string_view content_type;  ///< e.g. "text/javascript; charset=utf-8"
  std::string_view body;          ///< the file's bytes
};

/// Every file of server/web/, in name order.
[[nodiscard]] std::span<const WebAsset> web_assets();

/// The asset served at `path`, or nullptr.
[[nodiscard]] inline const WebAsset* find_web_asset(std::string_view path) {
  for (const WebAsset& a : web_assets())
    if (a.path == path) return &a;
  return nullptr;
}

}  // namespace tessera::server

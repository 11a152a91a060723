// The web page's files: embedded byte for byte, each at its path, served
// with its type and no caching, and referring to nothing off the server.
// (tests/server/web_page_test.py drives the page in a real browser.)
#include "server/web_assets.h"
#include "support/server_fixture.h"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace tessera::test {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string served_path(const fs::path& file) {
  return file.filename() == "index.html" ? "/" : "/ui/" + file.filename().string();
}

TEST(WebPage, EveryFileOfTheFolderIsEmbeddedByteForByte) {
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(source_path("server/web"))) {
    SCOPED_TRACE(e.path().string());
    const server::WebAsset* a = server::find_web_asset(served_path(e.path()));
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->body, read_file(e.path()));
    ++files;
  }
  EXPECT_EQ(server::web_assets().size(), files);
  ASSERT_NE(server::find_web_asset("/"), nullptr);
  EXPECT_EQ(server::find_web_asset("/")->content_type, "text/html; charset=utf-8");
  EXPECT_EQ(server::find_web_asset("/ui/app.js")->content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(server::find_web_asset("/ui/style.css")->content_type, "text/css; charset=utf-8");
  EXPECT_EQ(server::find_web_asset("/ui/missing.js"), nullptr);
}

TEST(WebPage, NoFileNamesAnotherHost) {
  // Absolute URLs and protocol-relative ones ("//host/...") in src, href,
  // url(), fetch or import would reach off the server.
  const std::regex off_server(R"((https?:|wss?:|ftp:)//|(src|href)\s*=\s*["']?//|url\(\s*["']?//|@import)",
                              std::regex::icase);
  for (const server::WebAsset& a : server::web_assets()) {
    SCOPED_TRACE(std::string(a.path));
    const std::string body(a.body);
    std::smatch m;
    EXPECT_FALSE(std::regex_search(body, m, off_server)) << m.str();
  }
}

TEST(WebPage, ServedWithItsTypeAndRevalidatedOnEveryLoad) {
  TestServer s;
  auto c = s.client();
  for (const server::WebAsset& a : server::web_assets()) {
    SCOPED_TRACE(std::string(a.path));
    auto r = c.Get(std::string(a.path).c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(r->body, a.body);
    EXPECT_EQ(r->get_header_value("Content-Type"), a.content_type);
    EXPECT_EQ(r->get_header_value("Cache-Control"), "no-cache");
    EXPECT_NE(r->get_header_value("Content-Security-Policy").find("default-src 'self'"), std::string::npos);
  }
  for (const char* path : {"/ui/missing.js", "/ui/.hidden", "/ui/"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_EQ(json_of(r)["error"]["code"], "not_found") << path;
  }
  auto post = c.Post("/", "{}", "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  EXPECT_EQ(post->get_header_value("Allow"), "GET");
}

}  // namespace
}  // namespace tessera::test

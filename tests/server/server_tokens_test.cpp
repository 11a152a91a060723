// With --token-file, every /v1 route and the web page need one of the
// file's bearer tokens (401 otherwise), the web page takes it once from a
// link into a cookie, logs and metrics see only the token's name; a server
// reachable from other machines refuses to start without tokens unless told
// --insecure.
#include "server/access_tokens.h"

#include "core/input_error.h"
#include "support/cli_run.h"
#include "support/serve_process.h"
#include "support/server_fixture.h"
#include "support/temp_dir.h"

#include <fstream>

namespace tessera::test {
namespace {

using server::AccessTokens;

const std::string kAlice = "alice-0123456789abcdef";
const std::string kBob = "b0b.token_with~all+chars/=";

std::string token_file(const TempDir& dir) {
  const std::string path = (dir / "tokens").string();
  std::ofstream(path) << "# who may render\n" << kAlice << " alice\n\n" << kBob << "\n";
  return path;
}

TEST(AccessTokens, ReadsTokensNamesAndSkipsComments) {
  const AccessTokens t = AccessTokens::parse("# c\n" + kAlice + " alice\r\n\n  " + kBob + "  \n", "tokens");
  EXPECT_EQ(t.size(), 2u);
  EXPECT_EQ(t.match(kAlice), "alice");
  EXPECT_EQ(t.match(kBob), "token2");  // unnamed: by its place
  EXPECT_EQ(t.match(kAlice.substr(1)), std::nullopt);
  EXPECT_EQ(t.match(kAlice + "x"), std::nullopt);
  EXPECT_EQ(t.match(""), std::nullopt);
}

TEST(AccessTokens, BadFilesNameTheLine) {
  const std::pair<std::string, std::string> bad[] = {
      {"short\n", "tokens:1"},
      {kAlice + "\n" + kAlice + " again\n", "tokens:2"},
      {"# only a comment\n", "lists no token"},
      {"ok-but-then-a-space-in-the-name " + std::string("bad name!") + "\n", "tokens:1"},
      {"token\"with\"quotes\"0123456\n", "tokens:1"},
  };
  for (const auto& [text, named] : bad) {
    try {
      (void)AccessTokens::parse(text, "tokens");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(named), std::string::npos) << e.what();
    }
  }
  TempDir dir;
  EXPECT_THROW((void)AccessTokens::load((dir / "missing").string()), InputError);
  EXPECT_THROW((void)AccessTokens::load(dir.path().string()), InputError);  // a directory
}

TEST(AccessTokens, HeaderAndCookieParsing) {
  EXPECT_EQ(server::bearer_token("Bearer abc"), "abc");
  EXPECT_EQ(server::bearer_token("bearer   abc  "), "abc");
  EXPECT_EQ(server::bearer_token("Basic abc"), "");
  EXPECT_EQ(server::bearer_token("Bearerabc"), "");
  EXPECT_EQ(server::cookie_value("a=1; tessera_token=xyz; b=2", "tessera_token"), "xyz");
  EXPECT_EQ(server::cookie_value("tessera_token_x=1", "tessera_token"), "");
}

server::ServerOptions options_with_tokens(const TempDir& dir) {
  server::ServerOptions o = test_options();
  o.token_file = token_file(dir);
  return o;
}

/// A test server that admits the token file's two tokens.
struct TokenServer {
  TempDir dir;
  TestServer server{options_with_tokens(dir)};
};

TEST(ServerTokens, EveryApiRouteAndThePageNeedAToken) {
  TokenServer ts;
  TestServer& s = ts.server;
  auto c = s.client();
  // Open: health checks and metrics.
  EXPECT_EQ(c.Get("/healthz")->status, 200);
  EXPECT_EQ(c.Get("/metrics")->status, 200);
  // Closed without a token, or with a wrong one, before any body is read.
  for (const char* path : {"/v1/jobs", "/v1/scenes", "/v1/jobs/j0123", "/", "/ui/app.js"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
    EXPECT_EQ(error_code(r), "unauthorized") << path;
    EXPECT_EQ(r->get_header_value("WWW-Authenticate"), "Bearer realm=\"tessera\"") << path;
  }
  auto wrong = c.Get("/v1/jobs", {{"Authorization", "Bearer " + kAlice + "x"}});
  EXPECT_EQ(wrong->status, 401);
  EXPECT_NE(wrong->body.find("not one of this server's"), std::string::npos) << wrong->body;
  auto post = post_json(c, "/v1/jobs", render_body(inline_box()));
  EXPECT_EQ(post->status, 401);
  EXPECT_EQ(s.server().metrics().jobs_in(server::JobState::Queued) + s.server().metrics().jobs_in(server::JobState::Done), 0u);

  // Either token opens everything.
  httplib::Client a = s.client();
  a.set_bearer_token_auth(kAlice);
  auto job = post_json(a, "/v1/jobs", render_body(inline_box()));
  ASSERT_EQ(job->status, 202) << job->body;
  const std::string id = json_of(job)["id"].get<std::string>();
  httplib::Client b = s.client();
  b.set_bearer_token_auth(kBob);
  EXPECT_EQ(b.Get(("/v1/jobs/" + id).c_str())->status, 200);
  EXPECT_EQ(b.Get("/")->status, 200);

  const auto m = c.Get("/metrics");
  EXPECT_EQ(metric(m->body, "tessera_token_requests_total{token=\"alice\"}"), 1.0);
  EXPECT_EQ(metric(m->body, "tessera_token_requests_total{token=\"token2\"}"), 2.0);
  EXPECT_EQ(metric(m->body, "tessera_unauthorized_requests_total"), 7.0);
  EXPECT_EQ(m->body.find(kAlice), std::string::npos);  // names only
}

TEST(ServerTokens, ThePageTakesTheTokenFromALinkIntoACookie) {
  TokenServer ts;
  auto c = ts.server.client();
  EXPECT_EQ(c.Get(("/?token=" + kAlice + "0").c_str())->status, 401);
  auto login = c.Get(("/?token=" + kAlice).c_str());
  ASSERT_TRUE(login);
  EXPECT_EQ(login->status, 303);
  EXPECT_EQ(login->get_header_value("Location"), "/");
  const std::string cookie = login->get_header_value("Set-Cookie");
  EXPECT_EQ(cookie.rfind("tessera_token=" + kAlice + ";", 0), 0u) << cookie;
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
  // What the page's scripts then fetch carries the cookie.
  const httplib::Headers with_cookie{{"Cookie", "theme=dark; tessera_token=" + kAlice}};
  EXPECT_EQ(c.Get("/v1/jobs", with_cookie)->status, 200);
  EXPECT_EQ(c.Get("/ui/app.js", with_cookie)->status, 200);
  EXPECT_EQ(c.Get("/v1/jobs", {{"Cookie", "tessera_token=" + kBob + "x"}})->status, 401);
}

TEST(ServeTokens, NonLoopbackAddressNeedsTokensOrInsecure) {
  const CliRun r = run_tessera("serve --host 0.0.0.0 --port 0 --ephemeral");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--token-file"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--insecure"), std::string::npos) << r.out;
  {
    ServeProcess insecure({"--host", "0.0.0.0", "--insecure", "--ephemeral"});
    ASSERT_GT(insecure.port(), 0);
    auto h = insecure.client().Get("/healthz");
    ASSERT_TRUE(h);
    EXPECT_EQ(h->status, 200);
  }
  TempDir dir;
  std::ofstream(dir / "tokens") << "short\n";
  const CliRun bad = run_tessera("serve --port 0 --ephemeral --token-file " + shell_quote((dir / "tokens").string()));
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("tokens:1"), std::string::npos) << bad.out;
}

}  // namespace
}  // namespace tessera::test

// --tls-cert/--tls-key: the same API over HTTPS, a certificate the client
// verifies, plain HTTP on the TLS port refused without harm, handshakes held
// to the header deadline, and bad certificate files named at start.
#include "server/tls_context.h"

#include "core/input_error.h"
#include "support/cli_run.h"
#include "support/server_fixture.h"
#include "support/temp_dir.h"

#include <fstream>

namespace tessera::test {
namespace {

using namespace std::chrono_literals;

/// A self-signed certificate for 127.0.0.1 and its key, made by the openssl
/// command; false when it could not be made.
bool make_certificate(const TempDir& dir) {
  const std::string cmd = "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=127.0.0.1 "
                          "-addext subjectAltName=IP:127.0.0.1 -keyout " + shell_quote((dir / "key.pem").string()) +
                          " -out " + shell_quote((dir / "cert.pem").string()) + " >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

server::ServerOptions tls_options(const TempDir& dir) {
  server::ServerOptions o = test_options();
  o.tls_cert = (dir / "cert.pem").string();
  o.tls_key = (dir / "key.pem").string();
  o.header_timeout_s = 1.0;
  return o;
}

httplib::Client tls_client(const TestServer& s, const TempDir& dir) {
  httplib::Client c("https://127.0.0.1:" + std::to_string(s.port()));
  c.set_ca_cert_path((dir / "cert.pem").string().c_str());
  c.enable_server_certificate_verification(true);
  c.set_connection_timeout(5, 0);
  c.set_read_timeout(60, 0);
  return c;
}

TEST(ServerTls, TheApiAnswersOverVerifiedTls) {
  TempDir dir;
  ASSERT_TRUE(make_certificate(dir));
  TestServer s(tls_options(dir));
  httplib::Client c = tls_client(s, dir);
  auto h = c.Get("/healthz");
  ASSERT_TRUE(h) << httplib::to_string(h.error());
  EXPECT_EQ(h->status, 200);
  auto r = c.Post("/v1/render", render_body(inline_box()).dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  const RgbImage img = decode(r->body);
  EXPECT_EQ(img.width, 16);
  // Several requests on one TLS connection, then a fault answered over TLS.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(c.Get("/v1/scenes")->status, 200);
  auto bad = c.Post("/v1/jobs", "{\"scene\":", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
}

TEST(ServerTls, PlainHttpOrAStalledHandshakeIsClosedAndOthersServed) {
  TempDir dir;
  ASSERT_TRUE(make_certificate(dir));
  TestServer s(tls_options(dir));
  {
    RawConnection plain(s.port());
    ASSERT_TRUE(plain.send("GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"));
    bool closed = false;
    const std::string a = plain.read_all(3000ms, &closed);
    EXPECT_TRUE(closed);
    EXPECT_EQ(raw_status(a), 0) << a.substr(0, 100);
  }
  {
    // A handshake that never completes is dropped at the header deadline.
    RawConnection stalled(s.port());
    ASSERT_TRUE(stalled.send(std::string("\x16\x03\x01", 3)));
    bool closed = false;
    (void)stalled.read_all(4000ms, &closed);
    EXPECT_TRUE(closed);
  }
  httplib::Client c = tls_client(s, dir);
  auto h = c.Get("/healthz");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, 200);
}

TEST(ServerTls, BadCertificateFilesAreNamed) {
  TempDir dir;
  ASSERT_TRUE(make_certificate(dir));
  std::ofstream(dir / "junk.pem") << "not a certificate\n";
  const std::string cert = (dir / "cert.pem").string(), key = (dir / "key.pem").string(),
                    junk = (dir / "junk.pem").string();
  try {
    server::TlsContext t(junk, key);
    ADD_FAILURE() << "a junk certificate was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(junk), std::string::npos) << e.what();
  }
  try {
    server::TlsContext t(cert, junk);
    ADD_FAILURE() << "a junk key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(junk), std::string::npos) << e.what();
  }
  const CliRun r = run_tessera("serve --port 0 --ephemeral --tls-cert " + shell_quote(cert));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--tls-key"), std::string::npos) << r.out;
  const CliRun j = run_tessera("serve --port 0 --ephemeral --tls-cert " + shell_quote(junk) + " --tls-key " + shell_quote(key));
  EXPECT_EQ(j.code, 2) << j.out;
  EXPECT_NE(j.out.find("junk.pem"), std::string::npos) << j.out;
}

}  // namespace
}  // namespace tessera::test

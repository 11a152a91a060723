// `tessera serve` honours SIGTERM within a second whatever its HTTP threads
// are doing: a request still being parsed is cut off, not waited for.
#include "support/serve_process.h"
#include "support/server_fixture.h"

#include <csignal>

namespace tessera::test {
namespace {

using namespace std::chrono_literals;

/// A glTF document of `n` empty nodes, all roots of its scene: seconds of
/// parsing and conversion for a million, from a body of ~10 MB.
std::string many_nodes_body(size_t n) {
  std::string roots, nodes;
  roots.reserve(n * 8);
  nodes.reserve(n * 3);
  for (size_t i = 0; i < n; ++i) {
    if (i) {
      roots += ',';
      nodes += ',';
    }
    roots += std::to_string(i);
    nodes += "{}";
  }
  return R"({"scene":{"gltf":{"asset":{"version":"2.0"},"scenes":[{"nodes":[)" + roots + R"(]}],"nodes":[)" + nodes +
         R"(]}},"config":{"width":8,"height":8,"spp":1}})";
}

TEST(ServeSignal, SigtermDuringAParseExitsWithinASecond) {
  ServeProcess srv({"--ephemeral"});
  ASSERT_GT(srv.port(), 0) << srv.first_line();
  const std::string body = many_nodes_body(1000000);
  RawConnection raw(srv.port());
  ASSERT_TRUE(raw.send("POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: " +
                       std::to_string(body.size()) + "\r\n\r\n" + body));
  std::this_thread::sleep_for(300ms);  // the body is in; parsing has begun
  const auto t0 = std::chrono::steady_clock::now();
  srv.signal(SIGTERM);
  const int code = srv.wait_exit(5s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(code, 0);
  EXPECT_LT(seconds, 1.0) << "SIGTERM took " << seconds << " s";
  // The parse was still running: its request had no answer.
  bool closed = false;
  EXPECT_EQ(raw_status(raw.read_all(1000ms, &closed)), 0);
}

}  // namespace
}  // namespace tessera::test

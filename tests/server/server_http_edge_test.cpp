// Lengths a proxy and the server could read differently are refused with a
// 400 before any body is read: the request-smuggling cases of RFC 9112 6.3.
#include "support/server_fixture.h"

namespace tessera::test {
namespace {

std::string post_with_lengths(int port, const std::vector<std::string>& lengths, const std::string& body) {
  RawConnection raw(port);
  EXPECT_TRUE(raw.connected());
  std::string req = "POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n";
  for (const auto& l : lengths) req += "Content-Length: " + l + "\r\n";
  req += "Connection: close\r\n\r\n" + body;
  EXPECT_TRUE(raw.send(req));
  return raw.read_all(std::chrono::milliseconds(5000));
}

int status_of(const std::string& answer) { return answer.size() > 12 ? std::atoi(answer.c_str() + 9) : 0; }

TEST(ServerHttpEdges, ConflictingOrMalformedContentLengthsAre400) {
  TestServer s;
  const std::string body = render_body(inline_box()).dump();
  const std::string n = std::to_string(body.size());
  for (const auto& lengths : std::vector<std::vector<std::string>>{{n, "5"}, {"-1"}, {"12abc"}, {"+3"}, {n, n + "0"}}) {
    const std::string answer = post_with_lengths(s.port(), lengths, body);
    EXPECT_EQ(status_of(answer), 400) << lengths[0] << "\n" << answer.substr(0, 300);
    EXPECT_NE(answer.find("Content-Length"), std::string::npos) << answer.substr(0, 300);
  }
  // The same length twice says one thing: accepted.
  EXPECT_EQ(status_of(post_with_lengths(s.port(), {n, n}, body)), 202);
  expect_still_serves(s);
}

}  // namespace
}  // namespace tessera::test

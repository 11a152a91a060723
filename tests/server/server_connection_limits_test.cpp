// What a slow or greedy client can hold of the server: its connections are
// capped per address, its headers must arrive within a deadline and within
// byte and line caps, its body at a minimum rate; other clients meanwhile
// are answered at once. Pipelined requests are answered in order.
#include "support/server_fixture.h"

#include <memory>
#include <vector>

namespace tessera::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

server::ServerOptions limited_options() {
  server::ServerOptions o = test_options();
  o.http_threads = 4;
  o.max_connections = 64;
  o.max_client_connections = 8;
  o.header_timeout_s = 2.0;
  o.read_timeout_s = 5;
  return o;
}

std::string error_code_of(const std::string& answer) {
  const size_t body = answer.find("\r\n\r\n");
  if (body == std::string::npos) return "";
  const nlohmann::json j = nlohmann::json::parse(answer.substr(body + 4), nullptr, false);
  return j.is_object() && j.contains("error") ? j["error"].value("code", "") : "";
}

TEST(ServerConnectionLimits, TricklingClientLeavesOthersAnsweredWithinASecond) {
  TestServer s(limited_options());
  // 200 connections from one address, each with one byte of a request line.
  std::vector<std::unique_ptr<RawConnection>> trickle;
  for (int i = 0; i < 200; ++i) {
    trickle.push_back(std::make_unique<RawConnection>(s.port(), "127.0.0.2"));
    ASSERT_TRUE(trickle.back()->connected()) << i;
    ASSERT_TRUE(trickle.back()->send("G"));
  }
  // Another client: health and a render answered at once (a 1 s read timeout).
  auto c = s.client(/*read_timeout_s=*/1);
  c.set_connection_timeout(1, 0);
  const auto t0 = Clock::now();
  auto h = c.Get("/healthz");
  ASSERT_TRUE(h) << "/healthz not answered within a second";
  EXPECT_EQ(h->status, 200);
  EXPECT_LT(Clock::now() - t0, 1s);
  auto r = post_json(c, "/v1/render", render_body(inline_box()));
  ASSERT_TRUE(r) << "a render from another client not answered";
  EXPECT_EQ(r->status, 200) << r->body;

  // Past the per-client cap the trickling ones were refused at once; the
  // ones held get a 408 at the header deadline.
  int refused = 0, timed_out = 0;
  for (auto& t : trickle) {
    const std::string a = t->read_all(6000ms);
    if (raw_status(a) == 503 && error_code_of(a) == "too_many_connections") ++refused;
    else if (raw_status(a) == 408 && error_code_of(a) == "timeout") ++timed_out;
  }
  EXPECT_EQ(refused, 200 - 8);
  EXPECT_EQ(timed_out, 8);
  EXPECT_GE(server_metric(s, "tessera_http_connections_refused_total"), 192.0);
  expect_still_serves(s);
}

TEST(ServerConnectionLimits, ServerWideCapRefusesPastIt) {
  server::ServerOptions o = limited_options();
  o.max_connections = 4;
  o.max_client_connections = 100;
  // The four must stay held while the fifth is tried: not dropped at the
  // header deadline, however slowly a loaded machine admits them.
  o.header_timeout_s = 30.0;
  TestServer s(o);
  std::vector<std::unique_ptr<RawConnection>> held;
  for (int i = 0; i < 4; ++i) {
    held.push_back(std::make_unique<RawConnection>(s.port(), "127.0.0.3"));
    ASSERT_TRUE(held.back()->send("G"));
  }
  // A fifth connection, from any address, is refused naming the flag (once
  // the four are admitted: each is as soon as a thread takes it).
  auto healthz_status = [&] {
    RawConnection extra(s.port());
    if (!extra.send("GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")) return std::string();
    return extra.read_all(3000ms);
  };
  std::string a;
  for (int i = 0; i < 300 && raw_status(a = healthz_status()) != 503; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(raw_status(a), 503) << a.substr(0, 300);
  EXPECT_NE(a.find("--max-connections"), std::string::npos) << a.substr(0, 300);
  held.clear();  // closed: room again
  for (int i = 0; i < 300 && raw_status(a = healthz_status()) != 200; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(raw_status(a), 200) << a.substr(0, 300);
  expect_still_serves(s);
}

TEST(ServerConnectionLimits, HeadersPastTheByteCapAre431AndReadingStops) {
  server::ServerOptions o = limited_options();
  o.max_header_lines = 1000000;  // the byte cap alone
  TestServer s(o);
  RawConnection raw(s.port());
  // 16 MiB of headers: far more than socket buffers hold, so the send can
  // only complete if the server keeps reading past its cap.
  std::string req = "GET /healthz HTTP/1.1\r\nHost: x\r\n";
  const std::string line = "X-Filler: " + std::string(1000, 'a') + "\r\n";
  std::string bulk;
  while (bulk.size() < (16u << 20)) bulk += line;
  EXPECT_TRUE(raw.send(req));
  EXPECT_FALSE(raw.send(bulk)) << "the server read 16 MiB of headers";
  const std::string a = raw.read_all(3000ms);
  EXPECT_EQ(raw_status(a), 431) << a.substr(0, 300);
  EXPECT_EQ(error_code_of(a), "headers_too_large");
  EXPECT_NE(a.find("exceed 65536 bytes"), std::string::npos) << a.substr(0, 300);
  expect_still_serves(s);
}

TEST(ServerConnectionLimits, TooManyHeaderLinesAre431) {
  TestServer s(limited_options());
  RawConnection raw(s.port());
  std::string req = "GET /healthz HTTP/1.1\r\nHost: x\r\n";
  for (int i = 0; i < 150; ++i) req += "X-" + std::to_string(i) + ": y\r\n";
  req += "\r\n";
  (void)raw.send(req);
  const std::string a = raw.read_all(3000ms);
  EXPECT_EQ(raw_status(a), 431) << a.substr(0, 300);
  EXPECT_NE(a.find("header lines"), std::string::npos) << a.substr(0, 300);
  // 90 lines are within the cap.
  RawConnection ok(s.port());
  std::string fine = "GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n";
  for (int i = 0; i < 90; ++i) fine += "X-" + std::to_string(i) + ": y\r\n";
  ASSERT_TRUE(ok.send(fine + "\r\n"));
  EXPECT_EQ(raw_status(ok.read_all(3000ms)), 200);
}

TEST(ServerConnectionLimits, HeadersTrickledPastTheDeadlineAre408) {
  server::ServerOptions o = limited_options();
  o.header_timeout_s = 1.0;
  TestServer s(o);
  RawConnection raw(s.port());
  const std::string req = "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Slow: " + std::string(40, 'z') + "\r\n\r\n";
  // One byte every 100 ms (each read arrives well within --read-timeout):
  // only the deadline for the whole header can stop it.
  size_t sent = 0;
  for (; sent < req.size(); ++sent) {
    if (!raw.send(req.substr(sent, 1))) break;
    std::this_thread::sleep_for(100ms);
  }
  const std::string a = raw.read_all(3000ms);
  EXPECT_LT(sent, req.size()) << "the whole trickled request was read";
  EXPECT_EQ(raw_status(a), 408) << a.substr(0, 300);
  EXPECT_NE(a.find("request line and headers"), std::string::npos) << a.substr(0, 300);
}

TEST(ServerConnectionLimits, BodyBelowTheMinimumRateIs408) {
  server::ServerOptions o = limited_options();
  o.header_timeout_s = 1.0;  // also the body's grace
  o.min_body_bytes_per_s = 1000;
  TestServer s(o);
  RawConnection raw(s.port());
  ASSERT_TRUE(raw.send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 100000\r\n\r\n{"));
  // 10 bytes every 100 ms = 100 bytes/s, a tenth of the minimum.
  bool closed = false;
  std::string a;
  for (int i = 0; i < 60 && !closed; ++i) {
    if (!raw.send(std::string(10, ' '))) break;
    a += raw.read_all(100ms, &closed);
  }
  a += raw.read_all(3000ms);
  EXPECT_EQ(raw_status(a), 408) << a.substr(0, 300);
  EXPECT_NE(a.find("bytes/s"), std::string::npos) << a.substr(0, 300);
}

TEST(ServerConnectionLimits, PipelinedRequestsAreAnsweredInOrder) {
  TestServer s;
  RawConnection raw(s.port());
  const std::string body = render_body(inline_box()).dump();
  const std::string req = "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"
                          "GET /v1/scenes HTTP/1.1\r\nHost: x\r\n\r\n"
                          "POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: " +
                          std::to_string(body.size()) + "\r\n\r\n" + body +
                          "GET /v1/nothing HTTP/1.1\r\nHost: x\r\n\r\n"
                          "GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n";
  ASSERT_TRUE(raw.send(req));  // in one write
  bool closed = false;
  const std::string a = raw.read_all(10000ms, &closed);
  EXPECT_TRUE(closed);
  std::vector<int> statuses;
  std::vector<size_t> at;
  for (size_t p = a.find("HTTP/1.1 "); p != std::string::npos; p = a.find("HTTP/1.1 ", p + 1)) {
    statuses.push_back(std::atoi(a.c_str() + p + 9));
    at.push_back(p);
  }
  ASSERT_EQ(statuses, (std::vector<int>{200, 200, 202, 404, 200})) << a.substr(0, 2000);
  EXPECT_NE(a.find("queue_length", at[0]), std::string::npos);
  EXPECT_LT(a.find("\"scenes\"", at[1]), at[2]);
  EXPECT_LT(a.find("\"status_url\"", at[2]), at[3]);
}

}  // namespace
}  // namespace tessera::test

#pragma once
/// The real server, in process, on a random loopback port, and what the
/// end-to-end tests talk to it with: cpp-httplib's client, raw sockets for
/// what a polite client would never send, and small request builders.
#include "io/exr_io.h"
#include "server/render_server.h"
#include "support/test_scenes.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

namespace tessera::test {

inline server::ServerOptions test_options() {
  server::ServerOptions o;
  o.host = "127.0.0.1";
  o.port = 0;  // any free port
  o.scenes_dir = source_path("scenes");
  o.http_threads = 8;
  o.max_queue = 64;
  o.max_body_bytes = 4u << 20;
  o.max_pixels = 256 * 256;
  o.max_samples = 256 * 256 * 64;
  o.read_timeout_s = 1;
  return o;
}

class TestServer {
 public:
  explicit TestServer(server::ServerOptions opt = test_options(), server::FrameRenderer render = server::render_here)
      : srv_(std::move(opt), std::move(render)) {
    port_ = srv_.bind();
    thread_ = std::thread([this] { srv_.run(); });
  }
  ~TestServer() {
    srv_.shutdown();
    thread_.join();
  }
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] server::RenderServer& server() { return srv_; }
  /// A fresh client with bounded timeouts (a hung server fails the test, not CI).
  [[nodiscard]] httplib::Client client(int read_timeout_s = 60) const {
    httplib::Client c("127.0.0.1", port_);
    c.set_connection_timeout(5, 0);
    c.set_read_timeout(read_timeout_s, 0);
    c.set_write_timeout(10, 0);
    return c;
  }

 private:
  server::RenderServer srv_;
  int port_ = -1;
  std::thread thread_;
};

inline nlohmann::json json_of(const httplib::Result& r) {
  if (!r) return nullptr;
  return nlohmann::json::parse(r->body, nullptr, false);
}

inline httplib::Result post_json(httplib::Client& c, const std::string& path, const nlohmann::json& body,
                                 const httplib::Headers& headers = {}) {
  return c.Post(path.c_str(), headers, body.dump(), "application/json");
}

/// Mean of every channel value of an image.
inline double mean_of(const RgbImage& img) {
  double mean = 0.0;
  for (float v : img.rgb) mean += v;
  return img.rgb.empty() ? 0.0 : mean / double(img.rgb.size());
}

inline nlohmann::json tiny_config(int size = 16, int spp = 1) {
  return {{"width", size}, {"height", size}, {"spp", {spp, 1}}, {"max_depth", 3}};
}

inline nlohmann::json named(const std::string& name) { return {{"name", name}}; }

/// A closed box (furnace) as an inline glTF: small, renders in milliseconds.
inline nlohmann::json inline_box() { return {{"gltf", furnace_box(vec3(0.5f), vec3(0.5f)).json()}}; }

inline nlohmann::json render_body(const nlohmann::json& scene, const nlohmann::json& config = tiny_config()) {
  return {{"scene", scene}, {"config", config}};
}

/// The error code of an API error answer ("" when there is none).
inline std::string error_code(const httplib::Result& r) {
  const nlohmann::json j = json_of(r);
  if (!j.is_object() || !j.contains("error") || !j["error"].is_object()) return "";
  return j["error"].value("code", "");
}
inline std::string error_field(const httplib::Result& r) {
  const nlohmann::json j = json_of(r);
  if (!j.is_object() || !j.contains("error") || !j["error"]["field"].is_string()) return "";
  return j["error"]["field"].get<std::string>();
}

/// Polls a job until it is final or `limit` passes; returns its last status.
inline nlohmann::json wait_job(const TestServer& s, const std::string& id, std::chrono::seconds limit = std::chrono::seconds(60)) {
  auto c = s.client();
  const auto end = std::chrono::steady_clock::now() + limit;
  nlohmann::json st;
  while (std::chrono::steady_clock::now() < end) {
    auto r = c.Get(("/v1/jobs/" + id).c_str());
    if (!r) break;
    st = nlohmann::json::parse(r->body);
    const std::string state = st.value("state", "");
    if (state == "done" || state == "failed" || state == "cancelled") return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return st;
}

/// The server answers health checks and still renders.
inline void expect_still_serves(const TestServer& s) {
  auto c = s.client();
  auto h = c.Get("/healthz");
  ASSERT_TRUE(h) << "no answer to /healthz";
  EXPECT_EQ(h->status, 200);
  auto r = post_json(c, "/v1/render", render_body(inline_box()));
  ASSERT_TRUE(r) << "no answer to a tiny render";
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/x-exr");
}

/// One value of a Prometheus text exposition (−1 when absent).
inline double metric(const std::string& text, const std::string& series) {
  size_t pos = 0;
  while ((pos = text.find(series + " ", pos)) != std::string::npos) {
    if (pos == 0 || text[pos - 1] == '\n') return std::stod(text.substr(pos + series.size() + 1));
    pos += series.size();
  }
  return -1.0;
}

inline double server_metric(const TestServer& s, const std::string& series) {
  auto c = s.client();
  auto r = c.Get("/metrics");
  return r ? metric(r->body, series) : -1.0;
}

/// Polls a metric until it reaches `value` (request counters are bumped
/// just after the answer is written); returns the last value seen.
inline double wait_metric(const TestServer& s, const std::string& series, double value) {
  double v = -1.0;
  for (int i = 0; i < 1000 && (v = server_metric(s, series)) < value; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  return v;
}

/// A raw TCP connection to the server, for bytes no polite client sends.
class RawConnection {
 public:
  /// Connects to the server's port on loopback, from `from` (another
  /// loopback address such as 127.0.0.2 stands for another client) if given.
  explicit RawConnection(int port, const char* from = nullptr) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (from) {
      sockaddr_in b{};
      b.sin_family = AF_INET;
      inet_pton(AF_INET, from, &b.sin_addr);
      if (::bind(fd_, reinterpret_cast<sockaddr*>(&b), sizeof b) != 0) return;
    }
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(uint16_t(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~RawConnection() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  [[nodiscard]] bool connected() const { return connected_; }
  /// Sends all of `bytes`; false if the server closed the connection first.
  bool send(const std::string& bytes) {
    size_t off = 0;
    while (off < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + off, bytes.size() - off, MSG_NOSIGNAL);
      if (n <= 0) return false;
      off += size_t(n);
    }
    return true;
  }
  /// Reads until the server closes the connection or `timeout` passes;
  /// `closed` tells which.
  std::string read_all(std::chrono::milliseconds timeout, bool* closed = nullptr) {
    std::string out;
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, int(left.count())) <= 0) break;
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        if (closed) *closed = true;
        return out;
      }
      out.append(buf, size_t(n));
    }
    if (closed) *closed = false;
    return out;
  }
  void close() {
    ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
  bool connected_ = false;
};

/// The status code of a raw HTTP answer (0 when there is none).
inline int raw_status(const std::string& answer) {
  if (answer.rfind("HTTP/1.", 0) != 0 || answer.size() < 12) return 0;
  return std::atoi(answer.c_str() + 9);
}

inline RgbImage decode(const std::string& exr_bytes) {
  return decode_exr(std::vector<uint8_t>(exr_bytes.begin(), exr_bytes.end()));
}

}  // namespace tessera::test

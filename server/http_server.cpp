#include "server/http_server.h"

#include "server/api_error.h"
#include "server/connection_pool.h"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

namespace tessera::server {
namespace {

const char* status_text(int status) {
  switch (status) {
    case 408: return "Request Timeout";
    case 431: return "Request Header Fields Too Large";
    default: return "Service Unavailable";
  }
}

/// A whole answer, written without reading the request: for connections
/// refused or faulted before the request could be parsed.
std::string canned_answer(int status, const char* code, const std::string& message) {
  const std::string body = dump_compact(error_body(status, code, message));
  std::string head = "HTTP/1.1 " + std::to_string(status) + " " + status_text(status) +
                     "\r\nContent-Type: application/json\r\nConnection: close\r\n";
  if (status == 503) head += "Retry-After: 1\r\n";
  return head + "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

/// Writes all of `text`; false if the connection broke first.
bool write_all(ConnectionStream& strm, const std::string& text) {
  for (size_t off = 0; off < text.size();) {
    const ssize_t n = strm.write(text.data() + off, text.size() - off);
    if (n <= 0) return false;
    off += size_t(n);
  }
  return true;
}

/// Requests from memory, answers into memory.
class MemoryStream final : public httplib::Stream {
 public:
  explicit MemoryStream(std::string_view in) : in_(in) {}
  bool is_readable() const override { return true; }
  bool is_writable() const override { return true; }
  ssize_t read(char* ptr, size_t size) override {
    const size_t n = std::min(size, in_.size() - pos_);
    std::memcpy(ptr, in_.data() + pos_, n);
    pos_ += n;
    return ssize_t(n);
  }
  ssize_t write(const char* ptr, size_t size) override {
    out_.append(ptr, size);
    return ssize_t(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = 1;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = 2;
  }
  int socket() const override { return -1; }
  [[nodiscard]] bool done() const { return pos_ >= in_.size(); }
  [[nodiscard]] std::string take() { return std::move(out_); }

 private:
  std::string_view in_;
  size_t pos_ = 0;
  std::string out_;
};

}  // namespace

std::string HttpServer::answer_bytes(std::string_view requests) {
  MemoryStream strm(requests);
  const size_t most = limits_.max_requests_per_connection;
  for (size_t n = 1; !strm.done() && n <= most; ++n) {
    bool closed = false;
    if (!process_request(strm, n == most, closed, nullptr) || closed) break;
  }
  return strm.take();
}

std::optional<FaultAnswer> fault_answer(StreamFault f, const ConnectionLimits& limits) {
  const auto s = [](std::chrono::milliseconds ms) { return std::to_string(ms.count() / 1000.0).substr(0, 4) + " s"; };
  switch (f) {
    case StreamFault::HeaderTimeout:
      return FaultAnswer{408, "timeout", "the request line and headers did not arrive within " + s(limits.header_timeout)};
    case StreamFault::HeaderTooLarge:
      return FaultAnswer{431, "headers_too_large",
                         "the request line and headers exceed " + std::to_string(limits.max_header_bytes) + " bytes"};
    case StreamFault::TooManyHeaderLines:
      return FaultAnswer{431, "headers_too_large",
                         "the request has more than " + std::to_string(limits.max_header_lines) + " header lines"};
    case StreamFault::BodyTooSlow:
      return FaultAnswer{408, "timeout",
                         "the request body arrived slower than " + std::to_string(limits.min_body_bytes_per_s) +
                             " bytes/s (after " + s(limits.body_grace) + ")"};
    case StreamFault::ReadTimeout:
      return FaultAnswer{408, "timeout", "the client sent nothing for " + s(limits.read_timeout)};
    default: return std::nullopt;
  }
}

HttpServer::HttpServer(HttpLimits limits, std::shared_ptr<const TlsContext> tls) : limits_(limits), tls_(std::move(tls)) {
  // Room for the refusals too: a connection past a cap is answered at once,
  // on a thread of its own, rather than queued behind the open ones.
  const size_t threads = limits_.max_connections + 32;
  const size_t warm = limits_.warm_threads;
  new_task_queue = [warm, threads] { return new ConnectionPool(warm, threads); };
  set_keep_alive_max_count(limits_.max_requests_per_connection);
}

void HttpServer::raise_backlog(int n) { ::listen(svr_sock_, n); }

void HttpServer::stop_serving() {
  stopping_ = true;
  stop();
}

size_t HttpServer::open_connections() const {
  std::lock_guard lock(mu_);
  return open_;
}

std::string HttpServer::admit(const std::string& ip) {
  std::lock_guard lock(mu_);
  if (open_ >= limits_.max_connections)
    return "the server has " + std::to_string(open_) + " connections open, its limit (--max-connections): retry later";
  const auto it = per_client_.find(ip);
  const size_t mine = it == per_client_.end() ? 0 : it->second;
  if (mine >= limits_.max_client_connections)
    return std::to_string(mine) + " connections from " + ip + " are open, the limit per client (--max-client-connections)";
  ++per_client_[ip];
  ++open_;
  return "";
}

void HttpServer::release(const std::string& ip) {
  std::lock_guard lock(mu_);
  --open_;
  if (auto it = per_client_.find(ip); it != per_client_.end() && --it->second == 0) per_client_.erase(it);
}

bool HttpServer::process_and_close_socket(int sock) {
  std::string ip;
  int port = 0;
  socket_address(sock, /*peer=*/true, ip, port);
  bool ok = false;
  {
    ConnectionStream strm(sock, limits_.stream, stopping_);
    ConnectionStream::Scope scope(&strm);
    if (const std::string refusal = admit(ip); !refusal.empty()) {
      ++refused_;
      // Over TLS no answer is possible before a handshake, which a refused
      // connection is not given: it is closed.
      if (!tls_) write_all(strm, canned_answer(503, "too_many_connections", refusal));
      strm.finish();
    } else {
      if (!tls_ || strm.start_tls(tls_->get())) ok = serve(strm);
      release(ip);
    }
  }
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return ok;
}

bool HttpServer::serve(ConnectionStream& strm) {
  bool ok = false;
  for (size_t n = 1; !stopping_; ++n) {
    // A new connection gets as long for its first byte as for its headers.
    if (!strm.begin_request(n == 1 ? limits_.stream.header_timeout : limits_.stream.idle_timeout)) break;
    const bool last = n >= limits_.max_requests_per_connection;
    bool closed = false;
    ok = process_request(strm, last, closed, [&strm](httplib::Request&) { strm.headers_done(); });
    // A request line that never completed gets no answer from cpp-httplib.
    if (!ok && strm.written() == 0)
      if (const auto a = fault_answer(strm.fault(), limits_.stream))
        write_all(strm, canned_answer(a->status, a->code, a->message));
    if (!ok || closed || last || strm.closing() || strm.fault() != StreamFault::None) break;
  }
  strm.finish();
  return ok;
}

}  // namespace tessera::server

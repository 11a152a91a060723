#include "server/connection_stream.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <openssl/ssl.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace tessera::server {
namespace {

using std::chrono::milliseconds;

/// Every wait is cut into slices this long, so a stopping server is noticed.
constexpr milliseconds kSlice{100};

thread_local ConnectionStream* t_current = nullptr;

/// poll() for `events` until `deadline` or `stopping`, in slices; the
/// revents, 0 on timeout or stop, −1 on error.
int poll_until(int fd, short events, std::chrono::steady_clock::time_point deadline, const std::atomic<bool>* stopping) {
  for (;;) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline || (stopping && *stopping)) return 0;
    const auto left = std::chrono::duration_cast<milliseconds>(deadline - now) + milliseconds(1);
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, int(std::min(left, kSlice).count()));
    if (r > 0) return p.revents;
    if (r < 0 && errno != EINTR) return -1;
  }
}

}  // namespace

void socket_address(int fd, bool peer, std::string& ip, int& port) {
  sockaddr_storage sa{};
  socklen_t len = sizeof sa;
  ip.clear();
  port = -1;
  if ((peer ? getpeername(fd, reinterpret_cast<sockaddr*>(&sa), &len) : getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len)) != 0)
    return;
  char text[INET6_ADDRSTRLEN] = {};
  if (sa.ss_family == AF_INET) {
    const auto* in = reinterpret_cast<const sockaddr_in*>(&sa);
    inet_ntop(AF_INET, &in->sin_addr, text, sizeof text);
    port = ntohs(in->sin_port);
  } else if (sa.ss_family == AF_INET6) {
    const auto* in6 = reinterpret_cast<const sockaddr_in6*>(&sa);
    inet_ntop(AF_INET6, &in6->sin6_addr, text, sizeof text);
    port = ntohs(in6->sin6_port);
  }
  ip = text;
}

ConnectionStream::ConnectionStream(int fd, const ConnectionLimits& limits, const std::atomic<bool>& stopping)
    : fd_(fd), limits_(limits), stopping_(stopping) {}

ConnectionStream::~ConnectionStream() { SSL_free(ssl_); }

bool ConnectionStream::start_tls(ssl_ctx_st* ctx) {
  // Non-blocking under TLS: a read may need more than one record, and
  // every wait must stay inside the deadlines.
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
  ssl_ = SSL_new(ctx);
  if (!ssl_ || SSL_set_fd(ssl_, fd_) != 1) return false;
  const Clock::time_point deadline = Clock::now() + limits_.header_timeout;
  for (;;) {
    const int r = SSL_accept(ssl_);
    if (r == 1) return true;
    const int e = SSL_get_error(ssl_, r);
    if (e != SSL_ERROR_WANT_READ && e != SSL_ERROR_WANT_WRITE) return false;
    if (poll_until(fd_, e == SSL_ERROR_WANT_READ ? POLLIN : POLLOUT, deadline, &stopping_) <= 0) return false;
  }
}

void ConnectionStream::finish() {
  if (ssl_) (void)SSL_shutdown(ssl_);  // one close_notify, not waiting for the peer's
  ::shutdown(fd_, SHUT_WR);
  // At most 256 KiB and half a second: enough for the client to read its
  // answer, never the rest of a body refused as too large.
  char sink[16384];
  const Clock::time_point end = Clock::now() + milliseconds(500);
  for (size_t drained = 0; drained < (256u << 10) && Clock::now() < end;) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) break;
    const ssize_t n = ::recv(fd_, sink, sizeof sink, MSG_DONTWAIT);
    if (n <= 0) break;
    drained += size_t(n);
  }
}

bool ConnectionStream::has_pending() const { return buffer_begin_ < buffer_end_ || (ssl_ && SSL_pending(ssl_) > 0); }

ssize_t ConnectionStream::receive(char* p, size_t n, const Deadline& deadline) {
  if (!ssl_) {
    if (!wait_readable(deadline)) return -1;
    ssize_t r;
    do r = ::recv(fd_, p, n, 0);
    while (r < 0 && errno == EINTR);
    if (r < 0) fault_ = errno == EAGAIN || errno == EWOULDBLOCK ? StreamFault::ReadTimeout : StreamFault::Closed;
    return r;
  }
  for (;;) {
    const int r = SSL_read(ssl_, p, int(std::min<size_t>(n, 1 << 30)));
    if (r > 0) return r;
    const int e = SSL_get_error(ssl_, r);
    if (e == SSL_ERROR_ZERO_RETURN) return 0;
    if (e == SSL_ERROR_WANT_READ) {
      if (!wait_readable(deadline)) return -1;
    } else if (e == SSL_ERROR_WANT_WRITE) {
      if (poll_until(fd_, POLLOUT, deadline.at, &stopping_) <= 0) {
        fault_ = deadline.fault;
        return -1;
      }
    } else {
      fault_ = StreamFault::Closed;
      return -1;
    }
  }
}

ConnectionStream* ConnectionStream::current() { return t_current; }

ConnectionStream::Scope::Scope(ConnectionStream* s) { t_current = s; }
ConnectionStream::Scope::~Scope() { t_current = nullptr; }

bool ConnectionStream::begin_request(milliseconds wait) {
  phase_ = Phase::Idle;
  fault_ = StreamFault::None;
  close_after_ = false;
  written_ = 0;
  if (!has_pending()) {
    const int r = poll_until(fd_, POLLIN, Clock::now() + wait, &stopping_);
    if (r <= 0) return false;
    char c;
    if (::recv(fd_, &c, 1, MSG_PEEK | MSG_DONTWAIT) <= 0) return false;  // closed, reset, or nothing after all
  }
  phase_ = Phase::Headers;
  header_deadline_ = Clock::now() + limits_.header_timeout;
  header_bytes_ = header_lines_ = 0;
  return true;
}

void ConnectionStream::headers_done() {
  phase_ = Phase::Body;
  body_start_ = Clock::now();
  body_bytes_ = 0;
}

ConnectionStream::Deadline ConnectionStream::read_deadline() const {
  Deadline d{Clock::now() + limits_.read_timeout, StreamFault::ReadTimeout};
  if (phase_ == Phase::Headers && header_deadline_ < d.at) d = {header_deadline_, StreamFault::HeaderTimeout};
  if (phase_ == Phase::Body && limits_.min_body_bytes_per_s > 0) {
    // The bytes read so far buy their time at the minimum rate, after the grace.
    const auto earned = std::chrono::microseconds(body_bytes_ * 1000000 / limits_.min_body_bytes_per_s);
    const Clock::time_point at = body_start_ + limits_.body_grace + std::chrono::duration_cast<Clock::duration>(earned);
    if (at < d.at) d = {at, StreamFault::BodyTooSlow};
  }
  return d;
}

bool ConnectionStream::wait_readable(const Deadline& deadline) {
  const int r = poll_until(fd_, POLLIN, deadline.at, &stopping_);
  if (r > 0 && !(r & (POLLERR | POLLNVAL))) return true;
  fault_ = r != 0 ? StreamFault::Closed : stopping_ ? StreamFault::Stopped : deadline.fault;
  return false;
}

bool ConnectionStream::account(const char* p, size_t n) {
  if (phase_ == Phase::Body) {
    body_bytes_ += n;
    return true;
  }
  header_bytes_ += n;
  header_lines_ += uint64_t(std::count(p, p + n, '\n'));
  if (header_bytes_ > limits_.max_header_bytes) fault_ = StreamFault::HeaderTooLarge;
  else if (header_lines_ > limits_.max_header_lines) fault_ = StreamFault::TooManyHeaderLines;
  return fault_ == StreamFault::None;
}

ssize_t ConnectionStream::read(char* ptr, size_t size) {
  if (fault_ != StreamFault::None) return -1;
  if (buffer_begin_ == buffer_end_) {
    // Large body reads go straight to the caller; the rest through the buffer,
    // which keeps what follows the current request.
    const bool direct = phase_ == Phase::Body && size >= kBufferSize;
    const ssize_t n = receive(direct ? ptr : buffer_, direct ? size : kBufferSize, read_deadline());
    if (n <= 0) return n;  // the peer is done sending, or fault_ says why not
    if (direct) return account(ptr, size_t(n)) ? n : -1;
    buffer_begin_ = 0;
    buffer_end_ = size_t(n);
  }
  const size_t n = std::min(size, buffer_end_ - buffer_begin_);
  if (!account(buffer_ + buffer_begin_, n)) return -1;
  std::memcpy(ptr, buffer_ + buffer_begin_, n);
  buffer_begin_ += n;
  return ssize_t(n);
}

ssize_t ConnectionStream::write(const char* ptr, size_t size) {
  const Clock::time_point deadline = Clock::now() + limits_.write_timeout;
  for (;;) {
    const int r = poll_until(fd_, POLLOUT, deadline, nullptr);
    if (r <= 0 || (r & (POLLERR | POLLHUP | POLLNVAL))) return -1;
    if (ssl_) {
      const int n = SSL_write(ssl_, ptr, int(std::min<size_t>(size, 1 << 30)));
      if (n > 0) {
        written_ += uint64_t(n);
        return n;
      }
      const int e = SSL_get_error(ssl_, n);
      if (e == SSL_ERROR_WANT_WRITE) continue;
      if (e == SSL_ERROR_WANT_READ && poll_until(fd_, POLLIN, deadline, nullptr) > 0) continue;  // renegotiation
      return -1;
    }
    const ssize_t n = ::send(fd_, ptr, size, MSG_NOSIGNAL);
    if (n >= 0) {
      written_ += uint64_t(n);
      return n;
    }
    if (errno != EINTR && errno != EAGAIN && errno != EWOULDBLOCK) return -1;
  }
}

bool ConnectionStream::is_readable() const {
  if (has_pending()) return true;
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, int(limits_.read_timeout.count())) > 0;
}

bool ConnectionStream::is_writable() const {
  pollfd p{fd_, POLLOUT, 0};
  return ::poll(&p, 1, int(limits_.write_timeout.count())) > 0 && !(p.revents & (POLLERR | POLLHUP | POLLNVAL));
}

void ConnectionStream::get_remote_ip_and_port(std::string& ip, int& port) const { socket_address(fd_, true, ip, port); }
void ConnectionStream::get_local_ip_and_port(std::string& ip, int& port) const { socket_address(fd_, false, ip, port); }

bool ConnectionStream::peer_closed() const {
  if (has_pending()) return false;
  pollfd p{fd_, short(POLLIN | POLLRDHUP), 0};
  if (::poll(&p, 1, 0) <= 0) return false;
  if (p.revents & (POLLERR | POLLHUP | POLLRDHUP | POLLNVAL)) return true;
  if (p.revents & POLLIN) {
    char c;
    const ssize_t r = ::recv(fd_, &c, 1, MSG_PEEK | MSG_DONTWAIT);
    return r == 0 || (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR);
  }
  return false;
}

}  // namespace tessera::server

#include "server/connection_stream.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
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

ConnectionStream* ConnectionStream::current() { return t_current; }

ConnectionStream::Scope::Scope(ConnectionStream* s) { t_current = s; }
ConnectionStream::Scope::~Scope() { t_current = nullptr; }

bool ConnectionStream::begin_request(milliseconds wait) {
  phase_ = Phase::Idle;
  fault_ = StreamFault::None;
  written_ = 0;
  if (buffer_begin_ == buffer_end_) {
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
    if (!wait_readable(read_deadline())) return -1;
    // Large body reads go straight to the caller; the rest through the buffer,
    // which keeps what follows the current request.
    const bool direct = phase_ == Phase::Body && size >= kBufferSize;
    ssize_t n;
    do n = ::recv(fd_, direct ? ptr : buffer_, direct ? size : kBufferSize, 0);
    while (n < 0 && errno == EINTR);
    if (n < 0) {
      fault_ = errno == EAGAIN || errno == EWOULDBLOCK ? StreamFault::ReadTimeout : StreamFault::Closed;
      return -1;
    }
    if (n == 0) return 0;  // the peer is done sending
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
    const ssize_t n = ::send(fd_, ptr, size, MSG_NOSIGNAL);
    if (n >= 0) {
      written_ += uint64_t(n);
      return n;
    }
    if (errno != EINTR && errno != EAGAIN && errno != EWOULDBLOCK) return -1;
  }
}

bool ConnectionStream::is_readable() const {
  if (buffer_begin_ < buffer_end_) return true;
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
  if (buffer_begin_ < buffer_end_) return false;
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

#pragma once
/// One client connection's bytes, as cpp-httplib reads requests from it and
/// writes answers to it, held to the bounds a thread-per-connection server
/// needs against slow or hostile clients:
///  - a request's line and headers must all arrive within a deadline and
///    are capped in bytes and in lines;
///  - a body must keep arriving at a minimum rate once a grace period is over;
///  - no single read or write waits longer than its timeout, and every wait
///    ends within a tenth of a second once the server stops;
///  - bytes read ahead of the current request (a pipelined next request)
///    stay buffered for it, so pipelined requests are answered in order;
///  - with TLS (start_tls) the same bounds hold, the handshake within the
///    header deadline.
/// cpp-httplib 0.11.4's own stream bounds each read only, and is made anew
/// for every request, dropping what it had read ahead.
#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

struct ssl_st;
struct ssl_ctx_st;

namespace tessera::server {

struct ConnectionLimits {
  std::chrono::milliseconds header_timeout{10000};  ///< request line and headers, from their first byte
  size_t max_header_bytes = 64 << 10;               ///< request line and headers together
  size_t max_header_lines = 100;                    ///< request line and header lines
  uint64_t min_body_bytes_per_s = 16 << 10;         ///< after body_grace
  std::chrono::milliseconds body_grace{10000};
  std::chrono::milliseconds read_timeout{5000};   ///< one read that gets no byte
  std::chrono::milliseconds write_timeout{5000};  ///< one write the peer takes nothing of
  std::chrono::milliseconds idle_timeout{5000};   ///< between two requests of a connection
};

/// Why a read failed; the answer a request gets for it.
enum class StreamFault {
  None,
  HeaderTimeout,   ///< 408
  HeaderTooLarge,  ///< 431
  TooManyHeaderLines,  ///< 431
  BodyTooSlow,     ///< 408
  ReadTimeout,     ///< 408
  Stopped,         ///< the server is stopping
  Closed,          ///< the peer closed or reset
};

class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(int fd, const ConnectionLimits& limits, const std::atomic<bool>& stopping);
  ~ConnectionStream() override;
  ConnectionStream(const ConnectionStream&) = delete;
  ConnectionStream& operator=(const ConnectionStream&) = delete;

  /// Makes this a TLS connection: the handshake must complete within the
  /// header deadline. False (the connection is to be closed) if it does not.
  bool start_tls(ssl_ctx_st* ctx);
  /// Ends the session (TLS close_notify), stops sending, and reads what the
  /// client still sends for a moment: closing with unread bytes would make
  /// the kernel reset the connection, and the client might lose the answer.
  void finish();

  bool is_readable() const override;
  bool is_writable() const override;
  ssize_t read(char* ptr, size_t size) override;
  ssize_t write(const char* ptr, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  int socket() const override { return fd_; }

  /// Waits at most `wait` for the first byte of the next request (buffered
  /// or arriving), then starts its header deadline. False if none came:
  /// idle, closed by the peer, or the server stopping.
  bool begin_request(std::chrono::milliseconds wait);
  /// The request's headers are in: reads from here on are its body's.
  void headers_done();
  [[nodiscard]] StreamFault fault() const { return fault_; }
  [[nodiscard]] const ConnectionLimits& limits() const { return limits_; }
  /// The answer being written ends the connection (it says Connection:
  /// close, and what the client sends after it is not read).
  void close_after_answer() { close_after_ = true; }
  [[nodiscard]] bool closing() const { return close_after_; }
  /// Bytes written for the current request (0: it has had no answer yet).
  [[nodiscard]] uint64_t written() const { return written_; }
  /// True once the peer closed or reset the connection. Bytes waiting to be
  /// read (a pipelined request) do not count as closed.
  [[nodiscard]] bool peer_closed() const;

  /// The stream of the connection this thread serves; null outside one.
  [[nodiscard]] static ConnectionStream* current();
  /// Makes `s` current() on this thread for the scope's lifetime.
  class Scope {
   public:
    explicit Scope(ConnectionStream* s);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
  };

 private:
  using Clock = std::chrono::steady_clock;
  enum class Phase { Idle, Headers, Body };

  /// The latest time the next byte may arrive in the current phase, and
  /// the fault it is if it does not.
  struct Deadline {
    Clock::time_point at;
    StreamFault fault;
  };
  [[nodiscard]] Deadline read_deadline() const;
  /// Waits until the socket is readable or the deadline; false (with
  /// fault_ set) when it is not.
  bool wait_readable(const Deadline& deadline);
  /// Counts `n` bytes handed to the parser against the phase's limits.
  bool account(const char* p, size_t n);
  /// At most `n` bytes from the socket (or the TLS session), waiting until
  /// the deadline; > 0 bytes, 0 at the end of the stream, −1 with fault_ set.
  ssize_t receive(char* p, size_t n, const Deadline& deadline);
  /// Bytes waiting in this process (read ahead, or decrypted by TLS).
  [[nodiscard]] bool has_pending() const;

  int fd_;
  ssl_st* ssl_ = nullptr;
  ConnectionLimits limits_;
  const std::atomic<bool>& stopping_;
  Phase phase_ = Phase::Idle;
  StreamFault fault_ = StreamFault::None;
  bool close_after_ = false;
  Clock::time_point header_deadline_{};
  Clock::time_point body_start_{};
  uint64_t header_bytes_ = 0, header_lines_ = 0, body_bytes_ = 0, written_ = 0;
  static constexpr size_t kBufferSize = 4096;
  char buffer_[kBufferSize];
  size_t buffer_begin_ = 0, buffer_end_ = 0;
};

/// The text of an IPv4 or IPv6 socket address, and its port.
void socket_address(int fd, bool peer, std::string& ip, int& port);

}  // namespace tessera::server

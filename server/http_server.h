#pragma once
/// cpp-httplib's server with its connections served by this service's own
/// loop: every connection through a ConnectionStream (deadlines for slow
/// clients, header caps, pipelined requests kept), a thread per connection
/// from a ConnectionPool, and caps on the connections open at once, in all
/// and per client address; a connection past a cap is answered 503 at once.
/// With a TlsContext every connection is TLS.
#include "server/connection_stream.h"
#include "server/tls_context.h"

#include <httplib.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

namespace tessera::server {

struct HttpLimits {
  ConnectionLimits stream;
  size_t warm_threads = 16;             ///< connection threads made at start
  size_t max_connections = 256;         ///< open at once; each has its thread
  size_t max_client_connections = 32;   ///< open at once from one address
  size_t max_requests_per_connection = 100;
};

/// The answer a request gets for a fault of its connection's stream:
/// status, code and message; nullopt for faults with no one to answer
/// (closed, stopping).
struct FaultAnswer {
  int status;
  const char* code;
  std::string message;
};
[[nodiscard]] std::optional<FaultAnswer> fault_answer(StreamFault f, const ConnectionLimits& limits);

class HttpServer : public httplib::Server {
 public:
  /// `tls`: serve TLS with it; null: plain HTTP.
  HttpServer(HttpLimits limits, std::shared_ptr<const TlsContext> tls);

  /// Debian's compiled cpp-httplib 0.11.4 listens with a backlog of 5, so a
  /// burst of clients would see dropped SYNs and second-long retries.
  void raise_backlog(int n);
  /// Stops accepting and ends every connection's waits within 0.1 s; listen
  /// returns once the handlers running now are done.
  void stop_serving();

  /// The answers to `requests` (one or more, pipelined), served as bytes
  /// from a connection would be, with no socket: every route, handler and
  /// error path, for the fuzzer.
  [[nodiscard]] std::string answer_bytes(std::string_view requests);

  [[nodiscard]] const HttpLimits& limits() const { return limits_; }
  [[nodiscard]] size_t open_connections() const;
  [[nodiscard]] uint64_t refused_connections() const { return refused_; }

 private:
  bool process_and_close_socket(int sock) override;
  /// Serves the requests of one admitted connection, in order.
  bool serve(ConnectionStream& strm);
  /// "" when a connection from `ip` may open now (and it is counted), else why not.
  std::string admit(const std::string& ip);
  void release(const std::string& ip);

  HttpLimits limits_;
  std::shared_ptr<const TlsContext> tls_;
  std::atomic<bool> stopping_{false};
  mutable std::mutex mu_;
  std::unordered_map<std::string, size_t> per_client_;
  size_t open_ = 0;
  std::atomic<uint64_t> refused_{0};
};

}  // namespace tessera::server

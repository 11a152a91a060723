#pragma once
/// What `tessera serve` is configured with: where it listens, where its
/// named scenes live, and the limits every request is held to.
#include <cstdint>
#include <string>

namespace tessera::server {

/// What a stopping server does with its jobs. Requeue: durable jobs (in
/// the job database) stay queued for the next start, the running one too;
/// the others are cancelled. Cancel: every unfinished job is cancelled.
/// Finish: every queued job is rendered first.
enum class ShutdownMode { Requeue, Cancel, Finish };

struct ServerOptions {
  std::string host = "127.0.0.1";  ///< loopback unless asked otherwise
  int port = 8080;                 ///< 0: any free port (see RenderServer::port())
  std::string scenes_dir = "scenes";
  int http_threads = 16;           ///< connection threads made at start (more are made as connections come)
  int max_connections = 256;       ///< connections open at once, a thread each; more → 503
  int max_client_connections = 32; ///< connections open at once from one address; more → 503
  int max_queue = 64;              ///< jobs waiting (not running); more → 503
  uint64_t max_pixels = 4096ull * 4096ull;       ///< width × height
  uint64_t max_samples = 1ull << 32;             ///< width × height × spp
  uint64_t max_body_bytes = 64ull << 20;         ///< request bodies (Content-Length)
  int max_threads = 0;             ///< per-job threads; 0: the machine's hardware threads
  int max_depth = 1024;            ///< config.max_depth
  int read_timeout_s = 5;          ///< per read or write on a connection that moves no byte
  double header_timeout_s = 10.0;  ///< a request's line and headers, from their first byte; 408 past it
  uint64_t max_header_bytes = 64ull << 10;  ///< request line and headers; 431 past it
  int max_header_lines = 100;      ///< request line and header lines; 431 past it
  uint64_t min_body_bytes_per_s = 16ull << 10;  ///< a body's rate once header_timeout_s has passed; 408 below it
  /// The data directory (job database and images): accepted jobs outlive
  /// the process. "" keeps everything in memory (tessera serve --ephemeral).
  std::string data_dir;
  int keep_jobs = 256;             ///< finished jobs kept; older ones are forgotten, rows and images with them
  uint64_t keep_bytes = 8ull << 30;  ///< bytes of finished images kept; the oldest go first past it
  /// The memory budget (--max-memory) that a request, the scene caches and
  /// in-memory images share (server/memory_budget.h); 0: half the machine's.
  uint64_t max_memory = 0;
  static constexpr uint64_t kFromBudget = UINT64_MAX;
  /// Built accels and light tables kept for reuse across jobs; kFromBudget:
  /// min(1 GiB, max_memory / 8).
  uint64_t scene_cache_bytes = kFromBudget;
  ShutdownMode on_shutdown = ShutdownMode::Requeue;
  /// The MPI ranks jobs render on (`serve --mpi`); 1: this process alone.
  int ranks = 1;
  bool log_requests = false;       ///< one line per request on stderr
  /// Bearer tokens (AccessTokens' file format) every /v1 route and the web
  /// page need; "" serves them to anyone who can connect.
  std::string token_file;
  /// TLS: the certificate chain and its private key (PEM); both or neither.
  std::string tls_cert, tls_key;

  /// max_threads with 0 resolved to the machine.
  [[nodiscard]] int resolved_max_threads() const;
};

}  // namespace tessera::server

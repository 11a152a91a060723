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
  int http_threads = 16;           ///< HTTP workers: parse, validate, wait, encode; never render
  int max_queue = 64;              ///< jobs waiting (not running); more → 503
  uint64_t max_pixels = 4096ull * 4096ull;       ///< width × height
  uint64_t max_samples = 1ull << 32;             ///< width × height × spp
  uint64_t max_body_bytes = 64ull << 20;         ///< request bodies (Content-Length)
  int max_threads = 0;             ///< per-job threads; 0: the machine's hardware threads
  int max_depth = 1024;            ///< config.max_depth
  int read_timeout_s = 5;          ///< per read on a connection (slow clients)
  /// The data directory (job database and images): accepted jobs outlive
  /// the process. "" keeps everything in memory (tessera serve --ephemeral).
  std::string data_dir;
  int keep_jobs = 256;             ///< finished jobs kept; older ones are forgotten, rows and images with them
  uint64_t keep_bytes = 8ull << 30;  ///< bytes of finished images kept; the oldest go first past it
  uint64_t scene_cache_bytes = 1ull << 30;  ///< built accels and light tables kept for reuse across jobs
  ShutdownMode on_shutdown = ShutdownMode::Requeue;
  bool log_requests = false;       ///< one line per request on stderr

  /// max_threads with 0 resolved to the machine.
  [[nodiscard]] int resolved_max_threads() const;
};

}  // namespace tessera::server

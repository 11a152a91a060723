/// `tessera serve`: the HTTP render service (server/), until SIGINT or SIGTERM.
#include "tools/cli_args.h"
#include "tools/cli_common.h"
#include "core/input_error.h"
#include "server/render_server.h"
#include "server/sqlite_db.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <optional>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>

#ifdef TESSERA_WITH_MPI
#include "cluster/mpi_runtime.h"
#include "tools/serve_ranks.h"
#endif

namespace tessera::cli {
namespace {

constexpr const char* kServeHelp = R"(usage: tessera serve [options]

Serves the render API over HTTP (see README, server/openapi.yaml) until
SIGINT or SIGTERM. Jobs run one at a time, each with exactly the threads its
config asks for; HTTP threads only parse, validate, queue and answer.

options:
  --host ADDR           address to listen on (default 127.0.0.1: loopback only);
                        any other address needs --token-file (or --insecure)
  --token-file FILE     bearer tokens, one per line ("TOKEN [NAME]"): every
                        /v1 route and the web page then need
                        "Authorization: Bearer TOKEN" (401 otherwise); the
                        page is opened once as /?token=TOKEN
  --insecure            serve a non-loopback address without tokens (anyone
                        who can connect may read, submit and delete jobs)
  --tls-cert FILE       serve HTTPS with this PEM certificate chain ...
  --tls-key FILE        ... and its PEM private key (both or neither)
  --port N              TCP port (default 8080; 0 = any free port, printed)
  --scenes DIR          folder of named scenes: DIR/NAME.gltf or .glb (default scenes)
  --http-threads N      connection threads made at start; more are made as
                        connections arrive, one per connection (default 16)
  --max-connections N   connections open at once; more get a 503 (default 256)
  --max-client-connections N
                        connections open at once from one address; more get
                        a 503 (default 32)
  --max-queue N         jobs waiting to render; beyond it 503 (default 64)
  --max-pixels N        width x height per job (default 16777216)
  --max-samples N       width x height x spp per job (default 4294967296)
  --max-body-bytes N    request body limit, 413 beyond (default 67108864)
  --max-threads N       threads per job, 422 beyond (default: hardware threads)
  --max-depth N         config.max_depth limit (default 1024)
  --read-timeout S      seconds a read or write may move no byte (default 5)
  --header-timeout S    seconds for a request's line and headers (default 10);
                        a body must then come at --min-body-rate; else 408
  --max-header-bytes N  request line and headers, 431 beyond (default 65536)
  --max-header-lines N  request line and header lines, 431 beyond (default 100)
  --min-body-rate B     bytes/s a body must keep up once --header-timeout has
                        passed (default 16384; 0 = no minimum)
  --data-dir DIR        where jobs and their images are kept, so accepted jobs
                        survive a restart or a crash (default ./tessera-data)
  --ephemeral           keep jobs in memory only: a restart loses them
  --keep-jobs N         finished jobs kept, oldest forgotten first with their
                        images (default 256); unfinished jobs always stay
  --keep-bytes B        bytes of finished images kept, likewise (default 2^33)
  --max-memory B        the server's memory budget (default: half the
                        machine's memory): a request may use half of it (over
                        it: 422 over_budget), the scene caches an eighth each,
                        images kept in memory (--ephemeral) a quarter
  --scene-cache-bytes N built accels and light tables kept for later jobs on
                        the same scene, least recently used out (default
                        min(2^30, --max-memory / 8); 0 = build for every job)
  --on-shutdown MODE    requeue (default: stored jobs stay queued for the next
                        start, the rest are cancelled), cancel or finish the
                        queued and running jobs
  --log                 one line per request on stderr
  --mpi                 under `mpirun -np N tessera serve --mpi ...`: rank 0
                        serves HTTP and renders each job across all N ranks
                        (tiles handed out as for `render --mpi`); the other
                        ranks load each job as rank 0 did (named scenes from
                        their own --scenes folder) and render tiles
  --mpi-timeout S       with --mpi: a rank silent S seconds while it holds a
                        tile or owes an answer stops every rank (default 300)
  -h, --help            this text
)";

int g_signal_pipe[2] = {-1, -1};

extern "C" void on_stop_signal(int sig) {
  const unsigned char b = static_cast<unsigned char>(sig);
  [[maybe_unused]] const ssize_t n = write(g_signal_pipe[1], &b, 1);  // async-signal-safe
}

/// Only this machine can connect: 127.0.0.0/8, ::1 or "localhost".
bool is_loopback(const std::string& host) {
  in_addr a4{};
  if (inet_pton(AF_INET, host.c_str(), &a4) == 1) return (ntohl(a4.s_addr) >> 24) == 127;
  in6_addr a6{};
  if (inet_pton(AF_INET6, host.c_str(), &a6) == 1) return IN6_IS_ADDR_LOOPBACK(&a6);
  return host == "localhost";
}

uint64_t parse_count(const std::string& flag, const std::string& v, uint64_t lo, uint64_t hi) {
  size_t pos = 0;
  unsigned long long x = 0;
  try {
    if (v.empty() || v[0] == '-') throw std::invalid_argument(v);
    x = std::stoull(v, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos == 0 || pos != v.size() || x < lo || x > hi)
    throw UsageError(flag + " expects an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + v + "'");
  return x;
}

/// Serves until SIGINT or SIGTERM, jobs rendered by `render`; `release`
/// runs once no job renders any more, before the process ends.
int serve(const server::ServerOptions& opt, server::FrameRenderer render, const std::function<void()>& release) {
  // SIGINT and SIGTERM: a handler (not sigwait, since libraries such as
  // OpenBLAS start threads of their own that block nothing) writes the signal
  // to a pipe; a watcher thread reads it and shuts the server down.
  if (pipe(g_signal_pipe) != 0) throw std::runtime_error("cannot create the signal pipe");
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // Our own threads (inheriting this mask) never take them; only the watcher
  // does, so no listen or render call is interrupted, and a sanitizer that
  // defers handlers to the next libc call finds the watcher in poll().
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  std::optional<server::RenderServer> made;
  try {
    made.emplace(opt, std::move(render));
  } catch (const server::StoreError& e) {
    throw InputError(InputError::Kind::Invalid, {}, e.what());  // the data directory is input: exit 2, one line
  }
  server::RenderServer& srv = *made;
  const int port = srv.bind();
  std::printf("tessera serve: listening on %s://%s:%d (scenes %s, %d threads per job at most, jobs %s%s)\n",
              opt.tls_cert.empty() ? "http" : "https", opt.host.c_str(), port, opt.scenes_dir.c_str(), opt.resolved_max_threads(),
              opt.data_dir.empty() ? "in memory only" : ("kept in " + opt.data_dir).c_str(),
              opt.ranks > 1 ? (", rendered across " + std::to_string(opt.ranks) + " MPI ranks").c_str() : "");
  std::fflush(stdout);

  std::atomic<bool> done{false};
  std::thread watcher([&] {
    pthread_sigmask(SIG_UNBLOCK, &stop_signals, nullptr);
    while (!done) {
      pollfd p{g_signal_pipe[0], POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      unsigned char sig = 0;
      if (read(g_signal_pipe[0], &sig, 1) != 1) continue;
      std::fprintf(stderr, "tessera serve: %s, shutting down (%s jobs)\n", sig == SIGINT ? "SIGINT" : "SIGTERM",
                   opt.on_shutdown == server::ShutdownMode::Cancel   ? "cancelling"
                   : opt.on_shutdown == server::ShutdownMode::Finish ? "finishing"
                                                                     : "keeping stored");
      // A signal is honoured within a second: jobs are requeued or
      // cancelled first, then a request still being parsed is cut off
      // rather than waited for (it was never accepted, or it is stored).
      if (!srv.shutdown(std::chrono::milliseconds(500))) {
        release();
        std::fprintf(stderr, "tessera serve: stopped (requests still being read or parsed were cut off)\n");
        std::fflush(stderr);
        _exit(0);
      }
      return;
    }
  });
  srv.run();
  done = true;
  watcher.join();
  srv.shutdown();
  release();
  std::fprintf(stderr, "tessera serve: stopped\n");
  return 0;
}

#ifdef TESSERA_WITH_MPI
/// `serve --mpi`: rank 0 serves, the others render its jobs' tiles.
int serve_across_ranks(server::ServerOptions opt, double rank_timeout_s) {
  const cluster::MpiRuntime mpi(cluster::MpiThreads::Serialized);
  opt.ranks = mpi.size();
  return cluster::run_on_every_rank(mpi, [&]() -> int {
    if (!mpi.root()) {
      // mpirun passes SIGINT and SIGTERM to every rank: rank 0 shuts the
      // service down and then lets the others go, so they wait for that.
      signal(SIGINT, SIG_IGN);
      signal(SIGTERM, SIG_IGN);
      serve_as_worker(opt);
      return 0;
    }
    return serve(opt, render_across_ranks(mpi, opt, rank_timeout_s), [&] { release_ranks(mpi); });
  });
}
#endif

}  // namespace

int run_serve(int argc, char** argv) {
  server::ServerOptions opt;
  opt.data_dir = "tessera-data";
  bool ephemeral = false, data_dir_given = false, insecure = false, mpi = false, mpi_timeout_given = false;
  double mpi_timeout_s = 300.0;
  for (ArgCursor args(argc, argv, "serve"); args.next();) {
    const std::string& a = args.arg();
    auto count = [&](uint64_t lo, uint64_t hi) { return parse_count(a, args.value(), lo, hi); };
    if (args.help()) {
      std::fputs(kServeHelp, stdout);
      return 0;
    } else if (a == "--host") opt.host = args.value();
    else if (a == "--port") opt.port = int(count(0, 65535));
    else if (a == "--scenes") opt.scenes_dir = args.value();
    else if (a == "--http-threads") opt.http_threads = int(count(1, 1024));
    else if (a == "--max-queue") opt.max_queue = int(count(1, 1 << 20));
    else if (a == "--max-pixels") opt.max_pixels = count(1, uint64_t(1) << 40);
    else if (a == "--max-samples") opt.max_samples = count(1, uint64_t(1) << 60);
    else if (a == "--max-body-bytes") opt.max_body_bytes = count(1, uint64_t(1) << 40);
    else if (a == "--max-threads") opt.max_threads = int(count(1, 1024));
    else if (a == "--max-depth") opt.max_depth = int(count(0, 100000));
    else if (a == "--read-timeout") opt.read_timeout_s = int(count(1, 3600));
    else if (a == "--header-timeout") opt.header_timeout_s = double(count(1, 3600));
    else if (a == "--max-header-bytes") opt.max_header_bytes = count(1024, uint64_t(1) << 24);
    else if (a == "--max-header-lines") opt.max_header_lines = int(count(2, 10000));
    else if (a == "--min-body-rate") opt.min_body_bytes_per_s = count(0, uint64_t(1) << 40);
    else if (a == "--max-connections") opt.max_connections = int(count(1, 100000));
    else if (a == "--max-client-connections") opt.max_client_connections = int(count(1, 100000));
    else if (a == "--data-dir") {
      opt.data_dir = args.value();
      data_dir_given = true;
      if (opt.data_dir.empty()) throw UsageError("--data-dir expects a directory");
    } else if (a == "--ephemeral") ephemeral = true;
    else if (a == "--keep-jobs") opt.keep_jobs = int(count(1, 1 << 24));
    else if (a == "--keep-bytes") opt.keep_bytes = count(0, uint64_t(1) << 50);
    else if (a == "--scene-cache-bytes") opt.scene_cache_bytes = count(0, uint64_t(1) << 48);
    else if (a == "--max-memory") opt.max_memory = count(uint64_t(1) << 20, uint64_t(1) << 50);
    else if (a == "--on-shutdown") {
      const std::string m = args.value();
      if (m == "requeue") opt.on_shutdown = server::ShutdownMode::Requeue;
      else if (m == "cancel") opt.on_shutdown = server::ShutdownMode::Cancel;
      else if (m == "finish") opt.on_shutdown = server::ShutdownMode::Finish;
      else throw UsageError("--on-shutdown expects requeue, cancel or finish, got '" + m + "'");
    } else if (a == "--log") opt.log_requests = true;
    else if (a == "--mpi") mpi = true;
    else if (a == "--mpi-timeout") {
      mpi_timeout_s = double(count(1, 10000000));
      mpi_timeout_given = true;
    } else if (a == "--token-file") opt.token_file = args.value();
    else if (a == "--insecure") insecure = true;
    else if (a == "--tls-cert") opt.tls_cert = args.value();
    else if (a == "--tls-key") opt.tls_key = args.value();
    else args.unknown();
  }
  if (mpi_timeout_given && !mpi) throw UsageError("--mpi-timeout applies with --mpi only");
  if (ephemeral && data_dir_given) throw UsageError("--ephemeral and --data-dir exclude each other");
  if (ephemeral) opt.data_dir.clear();
  if (opt.tls_cert.empty() != opt.tls_key.empty()) throw UsageError("--tls-cert and --tls-key go together");
  if (!is_loopback(opt.host) && opt.token_file.empty()) {
    if (!insecure)
      throw UsageError("--host " + opt.host +
                       " is reachable from other machines: give --token-file FILE (or --insecure to serve without tokens)");
    std::fprintf(stderr, "tessera serve: warning: serving %s without tokens (--insecure): anyone who can connect may "
                         "read, submit and delete jobs\n", opt.host.c_str());
  }

  if (!mpi) refuse_ranks_without_mpi("serve");
  if (mpi) {
#ifdef TESSERA_WITH_MPI
    return serve_across_ranks(opt, mpi_timeout_s);
#else
    throw UsageError("--mpi is not compiled in: rebuild with MPI installed (Debian: libopenmpi-dev)");
#endif
  }
  return serve(opt, server::render_here, [] {});
}

}  // namespace tessera::cli

#pragma once
/// The HTTP render service: cpp-httplib's server, the routes of the API
/// (see server/openapi.yaml), the job store and the dispatcher. HTTP worker
/// threads parse and validate requests, queue jobs, wait for them and encode
/// answers; the dispatcher's single thread renders. With a data directory
/// the jobs of an earlier run are read back at construction: the unfinished
/// ones queued again, in their order.
#include "server/access_tokens.h"
#include "server/dispatcher.h"
#include "server/frame_renderer.h"
#include "server/job_store.h"
#include "server/metrics.h"
#include "server/scene_source.h"
#include "server/server_options.h"

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>

namespace httplib {
struct Request;
struct Response;
}  // namespace httplib

namespace tessera::server {

class HttpServer;

class RenderServer {
 public:
  /// StoreError when opt.data_dir cannot be used (locked by another
  /// server, corrupt, of another schema, unwritable).
  /// `render`: how jobs are rendered (here, or across MPI ranks: opt.ranks).
  explicit RenderServer(ServerOptions opt, FrameRenderer render = render_here);
  ~RenderServer();
  RenderServer(const RenderServer&) = delete;
  RenderServer& operator=(const RenderServer&) = delete;

  /// Binds opt.host:opt.port (port 0: any free port); returns the port.
  /// Throws std::runtime_error when the address cannot be bound.
  int bind();
  /// Serves until shutdown(); call after bind(), on a thread of its own.
  void run();
  /// Stops accepting, cancels or finishes jobs (opt.on_shutdown), and makes
  /// run() return once the requests being handled are done; waits for that
  /// at most `grace`, and says whether it happened (a request still being
  /// parsed may take longer; the job store is consistent either way). Safe
  /// from any thread, more than once.
  bool shutdown(std::chrono::milliseconds grace = std::chrono::seconds(10));

  /// The answers to raw request bytes, as a connection would get them, with
  /// no socket (HttpServer::answer_bytes): for the fuzzer.
  [[nodiscard]] std::string answer_bytes(std::string_view requests);

  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] const ServerOptions& options() const { return opt_; }
  [[nodiscard]] Metrics& metrics() { return metrics_; }

  /// One route of the API. The table of them (routes(), render_server.cpp)
  /// is the one list: the handlers are registered from it, a 405's Allow
  /// header and the metrics' route labels are looked up in it.
  struct Route {
    std::string_view method;  ///< "GET", "POST", "PATCH" or "DELETE"
    /// The path, "{id}" standing for a job or batch id and "{file}" for a
    /// file name: the route's metrics label, and (with those as patterns)
    /// what a request path must match.
    std::string_view path;
    void (RenderServer::*handler)(const httplib::Request&, httplib::Response&) = nullptr;
    /// Instead of `handler`, for a POST or PATCH: gets the body, read under --max-body-bytes.
    void (RenderServer::*body_handler)(const httplib::Request&, const std::string& body, httplib::Response&) = nullptr;
  };
  [[nodiscard]] static std::span<const Route> routes();
  /// "GET, DELETE": the methods of the routes `path` matches, "" for none.
  [[nodiscard]] static std::string allowed_methods(const std::string& path);
  /// "GET /v1/jobs/{id}": the route a request belongs to, for metrics
  /// labels; "other" for none, so hostile paths cannot grow the label set.
  [[nodiscard]] static std::string route_label(const std::string& method, const std::string& path);

 private:
  void install_routes();
  void get_web_asset(const httplib::Request& req, httplib::Response& res);
  void get_healthz(const httplib::Request& req, httplib::Response& res);
  void get_metrics(const httplib::Request& req, httplib::Response& res);
  void post_render(const httplib::Request& req, const std::string& body, httplib::Response& res);
  void post_job(const httplib::Request& req, const std::string& body, httplib::Response& res);
  void get_jobs(const httplib::Request& req, httplib::Response& res);
  void get_job(const httplib::Request& req, httplib::Response& res);
  void patch_job(const httplib::Request& req, const std::string& body, httplib::Response& res);
  void get_job_events(const httplib::Request& req, httplib::Response& res);
  void delete_job(const httplib::Request& req, httplib::Response& res);
  void get_job_image(const httplib::Request& req, httplib::Response& res, bool png);
  void get_job_exr(const httplib::Request& req, httplib::Response& res) { get_job_image(req, res, false); }
  void get_job_png(const httplib::Request& req, httplib::Response& res) { get_job_image(req, res, true); }
  void post_batch(const httplib::Request& req, const std::string& body, httplib::Response& res);
  void get_batch(const httplib::Request& req, httplib::Response& res);
  void delete_batch(const httplib::Request& req, httplib::Response& res);
  void get_scenes(const httplib::Request& req, httplib::Response& res);

  /// `durable`: kept in the job database (asynchronous jobs with a data directory).
  [[nodiscard]] std::shared_ptr<Job> make_job(RenderRequest request, bool durable, const std::string& batch_id = {});
  /// A job of a checked request: queued with its bytes, loaded when it runs.
  [[nodiscard]] std::shared_ptr<Job> make_job(const CheckedRequest& request, bool durable, const std::string& batch_id = {});
  /// Stores (durably first, where the store is) and queues jobs, all or
  /// none; `requests` are their stored_request()s. ApiError 503 when the
  /// queue is full or the server stopping.
  void accept(const std::vector<std::shared_ptr<Job>>& jobs, const std::vector<Json>& requests,
              const std::shared_ptr<Batch>& batch = nullptr);
  [[nodiscard]] std::shared_ptr<Job> find_job(const httplib::Request& req) const;

  /// The 401 (or, for the web page's ?token= link, the cookie and redirect)
  /// a request without a valid token gets; false when it may go on.
  bool refuse_unauthorized(const httplib::Request& req, httplib::Response& res);

  ServerOptions opt_;
  AccessTokens tokens_;  ///< empty: no token needed
  Metrics metrics_;
  SceneLibrary scenes_;
  PreparedSceneCache prepared_;  ///< built accels, light tables and environments, for later jobs
  JobStore store_;
  Dispatcher dispatcher_;
  std::unique_ptr<HttpServer> http_;
  int port_ = -1;
  std::atomic<bool> draining_{false};
  std::atomic<bool> running_{false};
  std::mutex shutdown_mu_;
  bool shut_down_ = false;
};

}  // namespace tessera::server

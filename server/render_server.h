#pragma once
/// The HTTP render service: cpp-httplib's server, the routes of the API
/// (see server/openapi.yaml), the job store and the dispatcher. HTTP worker
/// threads parse and validate requests, queue jobs, wait for them and encode
/// answers; the dispatcher's single thread renders.
#include "server/dispatcher.h"
#include "server/job_store.h"
#include "server/metrics.h"
#include "server/scene_source.h"
#include "server/server_options.h"

#include <atomic>
#include <memory>
#include <mutex>

namespace httplib {
struct Request;
struct Response;
}  // namespace httplib

namespace tessera::server {

class HttpServer;

class RenderServer {
 public:
  explicit RenderServer(ServerOptions opt);
  ~RenderServer();
  RenderServer(const RenderServer&) = delete;
  RenderServer& operator=(const RenderServer&) = delete;

  /// Binds opt.host:opt.port (port 0: any free port); returns the port.
  /// Throws std::runtime_error when the address cannot be bound.
  int bind();
  /// Serves until shutdown(); call after bind(), on a thread of its own.
  void run();
  /// Stops accepting, cancels or finishes jobs (opt.on_shutdown), and makes
  /// run() return. Safe from any thread, more than once.
  void shutdown();

  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] const ServerOptions& options() const { return opt_; }
  [[nodiscard]] Metrics& metrics() { return metrics_; }

 private:
  void install_routes();
  void post_render(const httplib::Request& req, const std::string& body, httplib::Response& res);
  void post_job(const httplib::Request& req, const std::string& body, httplib::Response& res);
  void get_job(const httplib::Request& req, httplib::Response& res);
  void delete_job(const httplib::Request& req, httplib::Response& res);
  void get_job_image(const httplib::Request& req, httplib::Response& res, bool png);
  void post_batch(const httplib::Request& req, const std::string& body, httplib::Response& res);
  void get_batch(const httplib::Request& req, httplib::Response& res);
  void get_scenes(const httplib::Request& req, httplib::Response& res);

  [[nodiscard]] std::shared_ptr<Job> make_job(RenderRequest request, const std::string& batch_id = {});
  void submit(const std::vector<std::shared_ptr<Job>>& jobs);
  [[nodiscard]] std::shared_ptr<Job> find_job(const httplib::Request& req) const;

  ServerOptions opt_;
  Metrics metrics_;
  SceneLibrary scenes_;
  JobStore store_;
  Dispatcher dispatcher_;
  std::unique_ptr<HttpServer> http_;
  int port_ = -1;
  std::atomic<bool> draining_{false};
  std::atomic<bool> running_{false};
  std::mutex shutdown_mu_;
  bool shut_down_ = false;
};

/// The route pattern a request path belongs to, for metrics labels.
[[nodiscard]] std::string route_label(const std::string& method, const std::string& path);

}  // namespace tessera::server

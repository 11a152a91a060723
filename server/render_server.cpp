#include "server/render_server.h"

#include "server/api_error.h"
#include "server/base64.h"
#include "server/batch.h"
#include "server/http_server.h"
#include "server/json_body.h"
#include "server/memory_budget.h"
#include "server/render_request.h"
#include "server/web_assets.h"

#include <httplib.h>
#include <sys/socket.h>

#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <regex>
#include <stdexcept>
#include <thread>

namespace tessera::server {

namespace {

using httplib::Request;
using httplib::Response;
using Clock = std::chrono::steady_clock;

constexpr const char* kJsonType = "application/json";
constexpr const char* kExrType = "image/x-exr";
/// Header lines longer than this are refused by many clients (cpp-httplib's
/// own limit is 8192 bytes per line).
constexpr size_t kMaxStatsHeader = 7000;

void send_json(Response& res, int status, const nlohmann::json& j) {
  res.status = status;
  res.set_content(dump_compact(j), kJsonType);
}

void send_error(Response& res, const ApiError& e) {
  if (e.status() == 503) res.set_header("Retry-After", "1");
  send_json(res, e.status(), e.to_json());
}

const char* reason_code(int status) {
  switch (status) {
    case 400: return "bad_request";
    case 401: return "unauthorized";
    case 404: return "not_found";
    case 405: return "method_not_allowed";
    case 408: return "timeout";
    case 411: return "length_required";
    case 413: return "payload_too_large";
    case 414: return "uri_too_long";
    case 415: return "unsupported_media_type";
    case 416: return "range_not_satisfiable";
    case 500: return "internal";
    case 503: return "unavailable";
    default: return status < 500 ? "bad_request" : "internal";
  }
}

/// Runs a handler, turning every error into a JSON answer: ApiError and
/// InputError (bad input) into their 4xx, anything else into a 500, which
/// only a bug or exhaustion can cause.
template <typename F>
httplib::Server::Handler guarded(F f) {
  return [f](const Request& req, Response& res) {
    try {
      f(req, res);
    } catch (const ApiError& e) {
      send_error(res, e);
    } catch (const InputError& e) {
      send_error(res, to_api_error(e));
    } catch (const std::bad_alloc&) {
      send_error(res, ApiError(503, "out_of_memory", "the server ran out of memory for this request"));
    } catch (const std::exception& e) {
      send_error(res, ApiError(500, "internal", std::string("internal error: ") + e.what()));
    }
  };
}

/// guarded() for the POST routes: reads the body through cpp-httplib's
/// content reader, so Content-Length and chunked bodies alike are held to
/// --max-body-bytes while they arrive (0.11.4 applies its own limit to
/// Content-Length bodies only), then runs the handler on it.
template <typename F>
httplib::Server::HandlerWithContentReader guarded_body(size_t max_bytes, F f) {
  return [max_bytes, f](const Request& req, Response& res, const httplib::ContentReader& reader) {
    guarded([&](const Request& q, Response& r) {
      std::string body;
      bool over = false;
      const bool read = reader([&](const char* data, size_t len) {
        if (len > max_bytes - body.size()) {
          over = true;
          return false;  // stop reading: the rest is never buffered
        }
        body.append(data, len);
        return true;
      });
      if (over || (!read && r.status == 413)) {
        r.set_header("Connection", "close");  // the unread rest of the body cannot be skipped
        throw ApiError(413, "payload_too_large", "the request body exceeds this server's limit (--max-body-bytes)");
      }
      if (!read) {
        r.set_header("Connection", "close");
        if (!q.has_header("Content-Length") && !q.has_header("Transfer-Encoding"))
          throw ApiError(411, "length_required", "a POST needs a body: send a Content-Length (or Transfer-Encoding: chunked)");
        if (const ConnectionStream* c = ConnectionStream::current())
          if (const auto a = fault_answer(c->fault(), c->limits()); a && a->status == 408)
            throw ApiError(408, a->code, "the request body could not be read: " + a->message);
        throw ApiError(400, "malformed", "the request body could not be read (bad chunked encoding or a cut-off body)");
      }
      f(q, body, r);
    })(req, res);
  };
}

/// The stats for the X-Tessera-Stats header: the whole document when it is
/// short enough, else without its lists (warnings, per-thread figures), marked
/// "truncated"; the full document is in the EXR header and the job status.
std::string stats_header(const nlohmann::json& stats) {
  std::string s = dump_compact(stats);
  if (s.size() <= kMaxStatsHeader) return s;
  nlohmann::json small = stats;
  for (const char* k : {"warnings", "features_left_out", "thread_busy_seconds", "thread_tiles"}) {
    if (small.contains(k)) {
      small[std::string(k) + "_count"] = small[k].size();
      small.erase(k);
    }
  }
  small["truncated"] = true;
  s = dump_compact(small);
  return s.size() <= kMaxStatsHeader ? s : dump_compact({{"truncated", true}});
}

/// "chunked", any case, optionally padded (RFC 9112: the only transfer
/// coding a server must understand, and the one clients send).
bool is_chunked(std::string te) {
  for (char& c : te) c = char(std::tolower(static_cast<unsigned char>(c)));
  const size_t a = te.find_first_not_of(" \t"), b = te.find_last_not_of(" \t");
  return a != std::string::npos && te.substr(a, b - a + 1) == "chunked";
}

/// Why the request's Content-Length headers cannot be trusted, or "": more
/// than one with different values, or one that is not a decimal number.
std::string content_length_problem(const Request& req) {
  const size_t n = req.get_header_value_count("Content-Length");
  std::string first;
  for (size_t i = 0; i < n; ++i) {
    const std::string v = req.get_header_value("Content-Length", i);
    if (v.empty() || v.size() > 19 || v.find_first_not_of("0123456789") != std::string::npos)
      return "Content-Length '" + v.substr(0, 32) + "' is not a length (a decimal number of bytes)";
    if (i == 0) first = v;
    else if (v != first) return "two Content-Length headers with different values ('" + first + "', '" + v.substr(0, 32) + "')";
  }
  return "";
}

bool wants_json(const Request& req) {
  return req.get_header_value("Accept").find(kJsonType) != std::string::npos;
}

/// An Accept header naming image/png (and not JSON, which wins: it carries the stats).
bool wants_png(const Request& req) {
  return !wants_json(req) && req.get_header_value("Accept").find("image/png") != std::string::npos;
}

std::string job_url(const std::string& id) { return "/v1/jobs/" + id; }

nlohmann::json job_links(const Job& j) {
  return {{"id", j.id()},
          {"status_url", job_url(j.id())},
          {"image_url", job_url(j.id()) + "/image.exr"},
          {"image_png_url", job_url(j.id()) + "/image.png"},
          {"preview_url", job_url(j.id()) + "/preview.png"},
          {"events_url", job_url(j.id()) + "/events"}};
}

/// An integer query parameter in [lo, hi]; `fallback` when absent; 422 naming it otherwise.
int64_t query_integer(const Request& req, const char* name, int64_t lo, int64_t hi, int64_t fallback) {
  if (!req.has_param(name)) return fallback;
  const std::string v = req.get_param_value(name);
  int64_t x = 0;
  size_t digits = 0;
  for (char c : v) {
    if (c < '0' || c > '9' || ++digits > 18) {
      digits = 0;
      break;
    }
    x = x * 10 + (c - '0');
  }
  if (digits == 0 || x < lo || x > hi)
    throw ApiError(422, "invalid",
                   std::string(name) + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "], got '" + v.substr(0, 40) + "'",
                   name);
  return x;
}

/// One Server-Sent Event: its name and the job's status as its data.
std::string sse_event(const char* name, const nlohmann::json& data) {
  return std::string("event: ") + name + "\ndata: " + dump_compact(data) + "\n\n";
}

/// A route's path as the regex cpp-httplib matches: "{id}" becomes the id
/// (captured: req.matches[1]), "{file}" a file name, everything else stands
/// for itself.
std::string route_pattern(std::string_view path) {
  static const std::string kId = "([0-9a-z]{1,40})";
  static const std::string kFile = "([A-Za-z0-9_-][A-Za-z0-9._-]{0,63})";
  std::string re;
  for (size_t i = 0; i < path.size(); ++i) {
    if (path.substr(i, 4) == "{id}") {
      re += kId;
      i += 3;
    } else if (path.substr(i, 6) == "{file}") {
      re += kFile;
      i += 5;
    } else {
      if (std::string_view(".[]{}()\\*+?^$|").find(path[i]) != std::string_view::npos) re += '\\';
      re += path[i];
    }
  }
  return re;
}

/// routes(), each with its pattern compiled.
const std::vector<std::regex>& route_regexes() {
  static const std::vector<std::regex> res = [] {
    std::vector<std::regex> v;
    for (const RenderServer::Route& r : RenderServer::routes()) v.emplace_back(route_pattern(r.path));
    return v;
  }();
  return res;
}

/// The name of the token the request on this thread presented ("" for
/// none), for the request log.
thread_local std::string t_token_name;

constexpr const char* kTokenCookie = "tessera_token";

/// The API and the web page need a token; /healthz and /metrics stay open
/// to load balancers and scrapers.
bool needs_token(const std::string& path) {
  return path == "/" || path.rfind("/v1/", 0) == 0 || path == "/v1" || path.rfind("/ui/", 0) == 0;
}

HttpLimits http_limits(const ServerOptions& opt) {
  using std::chrono::milliseconds;
  HttpLimits l;
  l.stream.header_timeout = milliseconds(int64_t(opt.header_timeout_s * 1000));
  l.stream.body_grace = l.stream.header_timeout;
  l.stream.max_header_bytes = opt.max_header_bytes;
  l.stream.max_header_lines = opt.max_header_lines;
  l.stream.min_body_bytes_per_s = opt.min_body_bytes_per_s;
  l.stream.read_timeout = milliseconds(int64_t(opt.read_timeout_s) * 1000);
  l.stream.write_timeout = l.stream.read_timeout;
  l.stream.idle_timeout = milliseconds(int64_t(std::min(opt.read_timeout_s, 5)) * 1000);
  l.warm_threads = size_t(std::max(1, opt.http_threads));
  l.max_connections = size_t(std::max(1, opt.max_connections));
  l.max_client_connections = size_t(std::max(1, opt.max_client_connections));
  return l;
}

}  // namespace

std::span<const RenderServer::Route> RenderServer::routes() {
  using S = RenderServer;
  static constexpr Route kRoutes[] = {
      {"GET", "/", &S::get_web_asset},
      {"GET", "/ui/{file}", &S::get_web_asset},
      {"GET", "/healthz", &S::get_healthz},
      {"GET", "/metrics", &S::get_metrics},
      {"GET", "/v1/scenes", &S::get_scenes},
      {"POST", "/v1/render", nullptr, &S::post_render},
      {"POST", "/v1/jobs", nullptr, &S::post_job},
      {"GET", "/v1/jobs", &S::get_jobs},
      {"GET", "/v1/jobs/{id}", &S::get_job},
      {"PATCH", "/v1/jobs/{id}", nullptr, &S::patch_job},
      {"DELETE", "/v1/jobs/{id}", &S::delete_job},
      {"GET", "/v1/jobs/{id}/events", &S::get_job_events},
      {"GET", "/v1/jobs/{id}/image.exr", &S::get_job_exr},
      {"GET", "/v1/jobs/{id}/image.png", &S::get_job_png},
      {"GET", "/v1/jobs/{id}/preview.png", &S::get_job_png},
      {"POST", "/v1/batches", nullptr, &S::post_batch},
      {"GET", "/v1/batches/{id}", &S::get_batch},
      {"DELETE", "/v1/batches/{id}", &S::delete_batch},
  };
  return kRoutes;
}

std::string RenderServer::allowed_methods(const std::string& path) {
  std::string allow;
  if (path.size() > 256) return allow;
  const std::span<const Route> r = routes();
  for (size_t i = 0; i < r.size(); ++i)
    if (std::regex_match(path, route_regexes()[i]) && allow.find(r[i].method) == std::string::npos)
      allow += (allow.empty() ? "" : ", ") + std::string(r[i].method);
  return allow;
}

std::string RenderServer::route_label(const std::string& method, const std::string& path) {
  if (path.size() > 256) return "other";
  const std::span<const Route> r = routes();
  for (size_t i = 0; i < r.size(); ++i)
    if (method == r[i].method && std::regex_match(path, route_regexes()[i]))
      return std::string(r[i].method) + " " + std::string(r[i].path);
  return "other";
}

RenderServer::RenderServer(ServerOptions opt, FrameRenderer render)
    : opt_(std::move(opt)),
      tokens_(opt_.token_file.empty() ? AccessTokens() : AccessTokens::load(opt_.token_file)),
      scenes_(opt_.scenes_dir, memory_shares(opt_).loaded_scenes),
      prepared_(size_t(memory_shares(opt_).scene_cache)),
      store_(RetentionLimits{size_t(std::max(1, opt_.keep_jobs)), memory_shares(opt_).kept_images},
             opt_.data_dir.empty() ? nullptr : std::make_unique<DataDir>(opt_.data_dir)),
      dispatcher_(
          metrics_, store_, [this](const Json& body) { return parse_render_request(body, scenes_, prepared_, opt_); },
          size_t(std::max(0, opt_.max_queue)), prepared_, std::move(render)),
      http_(std::make_unique<HttpServer>(
          http_limits(opt_),
          opt_.tls_cert.empty() ? nullptr : std::make_shared<const TlsContext>(opt_.tls_cert, opt_.tls_key))) {
  install_routes();
  metrics_.set_ranks(opt_.ranks);
  (void)dispatcher_.submit(store_.recover(&metrics_), /*recovered=*/true);
  store_.retain();  // limits lowered since the last run apply at once
}

RenderServer::~RenderServer() { shutdown(); }

std::string RenderServer::answer_bytes(std::string_view requests) { return http_->answer_bytes(requests); }

void RenderServer::install_routes() {
  HttpServer& s = *http_;
  s.set_payload_max_length(opt_.max_body_bytes);
  s.set_read_timeout(opt_.read_timeout_s, 0);
  s.set_write_timeout(opt_.read_timeout_s, 0);
  s.set_keep_alive_timeout(std::min(opt_.read_timeout_s, 5));  // announced in Keep-Alive; ConnectionStream enforces it
  // Headers and body go out in separate writes: without TCP_NODELAY, Nagle
  // and the peer's delayed ACK add ~40 ms to every answer.
  s.set_tcp_nodelay(true);

  // Before routing, so before any body is read. Chunked bodies are read by
  // the POST routes under the body limit (guarded_body); any other transfer
  // coding has no length cpp-httplib could read, so it is refused.
  s.set_pre_routing_handler([this](const Request& req, Response& res) {
    t_token_name.clear();
    if (refuse_unauthorized(req, res)) return httplib::Server::HandlerResponse::Handled;
    // A length a proxy and this server could read differently (RFC 9112
    // 6.3: a request smuggling vector) is refused before the body is read.
    if (const std::string bad = content_length_problem(req); !bad.empty()) {
      res.set_header("Connection", "close");
      send_json(res, 400, error_body(400, "bad_request", bad, "Content-Length"));
      return httplib::Server::HandlerResponse::Handled;
    }
    // A body declared over the limit is refused unread (cpp-httplib would
    // read and drop all of it), and its connection closed.
    if (req.has_header("Content-Length") && std::stoull(req.get_header_value("Content-Length")) > opt_.max_body_bytes) {
      res.set_header("Connection", "close");
      send_json(res, 413,
                error_body(413, "payload_too_large",
                           "the request body of " + req.get_header_value("Content-Length") +
                               " bytes exceeds this server's limit of " + std::to_string(opt_.max_body_bytes) +
                               " (--max-body-bytes)",
                           "Content-Length"));
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.has_header("Transfer-Encoding") && !is_chunked(req.get_header_value("Transfer-Encoding"))) {
      res.set_header("Connection", "close");
      send_json(res, 411,
                error_body(411, "length_required",
                           "Transfer-Encoding '" + req.get_header_value("Transfer-Encoding").substr(0, 64) +
                               "' is not accepted: send a Content-Length or Transfer-Encoding: chunked",
                           "Transfer-Encoding"));
      return httplib::Server::HandlerResponse::Handled;
    }
    // cpp-httplib parses form bodies itself (and caps url-encoded ones at
    // 8 KiB with a 413): a JSON API says what it wants instead, whatever the size.
    const std::string type = req.get_header_value("Content-Type");
    if (type.rfind("application/x-www-form-urlencoded", 0) == 0 || type.rfind("multipart/form-data", 0) == 0) {
      res.set_header("Connection", "close");
      send_json(res, 415,
                error_body(415, "unsupported_media_type", "send the body as Content-Type: application/json, not " + type,
                           "Content-Type"));
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // Statuses cpp-httplib sets itself (413, 400, 404 ...) get the JSON error body too.
  s.set_error_handler(httplib::Server::HandlerWithResponse([](const Request& req, Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    // Headers cut off by a bound of the connection (cpp-httplib says 400).
    if (const ConnectionStream* c = ConnectionStream::current())
      if (const auto a = fault_answer(c->fault(), c->limits())) {
        res.set_header("Connection", "close");
        send_json(res, a->status, error_body(a->status, a->code, a->message));
        return httplib::Server::HandlerResponse::Handled;
      }
    // A known path asked with the wrong method is a 405 naming the right ones, not a 404.
    if (res.status == 404) {
      if (const std::string allow = allowed_methods(req.path); !allow.empty()) {
        res.set_header("Allow", allow);
        send_json(res, 405, error_body(405, "method_not_allowed", req.method.substr(0, 16) + " " + req.path + ": use " + allow));
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    const std::string msg = res.status == 413 ? "the request body exceeds this server's limit (--max-body-bytes)"
                                              : std::string("HTTP ") + std::to_string(res.status);
    send_json(res, res.status, error_body(res.status, reason_code(res.status), msg));
    return httplib::Server::HandlerResponse::Handled;
  }));
  s.set_exception_handler([](const Request&, Response& res, std::exception_ptr) {
    send_error(res, ApiError(500, "internal", "internal error"));
  });
  s.set_logger([this](const Request& req, const Response& res) {
    // Called once the answer is written: one that says Connection: close
    // (its request's body was not read, or not all of it) ends the connection.
    if (ConnectionStream* c = ConnectionStream::current(); c && res.get_header_value("Connection") == "close")
      c->close_after_answer();
    metrics_.request(route_label(req.method, req.path), res.status);
    if (opt_.log_requests)
      std::fprintf(stderr, "%s:%d %s %s %s %d %zu\n", req.remote_addr.c_str(), req.remote_port,
                   t_token_name.empty() ? "-" : t_token_name.c_str(), req.method.c_str(), req.path.substr(0, 200).c_str(),
                   res.status, res.body.size());
  });

  const size_t max_body = opt_.max_body_bytes;
  for (const Route& r : routes()) {
    const std::string pattern = route_pattern(r.path);
    if (r.body_handler) {
      auto h = guarded_body(max_body, [this, f = r.body_handler](const Request& q, const std::string& b, Response& res) {
        (this->*f)(q, b, res);
      });
      if (r.method == "POST") s.Post(pattern, h);
      else if (r.method == "PATCH") s.Patch(pattern, h);
      else throw std::logic_error("route " + std::string(r.path) + ": a body only for a POST or PATCH");
      continue;
    }
    const httplib::Server::Handler h = guarded([this, f = r.handler](const Request& q, Response& res) { (this->*f)(q, res); });
    if (r.method == "GET") s.Get(pattern, h);
    else if (r.method == "POST") s.Post(pattern, h);
    else if (r.method == "DELETE") s.Delete(pattern, h);
    else if (r.method == "PATCH") s.Patch(pattern, h);
    else throw std::logic_error("route " + std::string(r.path) + ": method " + std::string(r.method) + " not served");
  }
}

bool RenderServer::refuse_unauthorized(const Request& req, Response& res) {
  if (tokens_.empty() || !needs_token(req.path)) return false;
  // Views into these: they must outlive `presented`.
  const std::string authorization = req.get_header_value("Authorization"), cookie = req.get_header_value("Cookie");
  std::string_view presented = bearer_token(authorization);
  if (presented.empty()) presented = cookie_value(cookie, kTokenCookie);
  if (const std::optional<std::string> name = tokens_.match(presented)) {
    t_token_name = *name;
    metrics_.authorized(*name);
    return false;
  }
  // The web page's link "/?token=T": the browser keeps the token in a cookie
  // its own fetches, event streams and images send, and the address bar
  // loses it.
  if (req.method == "GET" && req.path == "/" && req.has_param("token")) {
    const std::string t = req.get_param_value("token");
    if (const std::optional<std::string> name = tokens_.match(t)) {
      t_token_name = *name;
      metrics_.authorized(*name);
      res.status = 303;
      res.set_header("Location", "/");
      res.set_header("Cache-Control", "no-store");
      res.set_header("Set-Cookie", std::string(kTokenCookie) + "=" + t + "; Path=/; HttpOnly; SameSite=Strict" +
                                       (opt_.tls_cert.empty() ? "" : "; Secure"));
      return true;
    }
  }
  metrics_.unauthorized();
  res.set_header("WWW-Authenticate", "Bearer realm=\"tessera\"");
  res.set_header("Connection", "close");  // a body it may have sent is not read
  send_json(res, 401,
            error_body(401, "unauthorized",
                       presented.empty() ? "this server needs a token: send Authorization: Bearer TOKEN"
                                         : "the token is not one of this server's (--token-file)",
                       "Authorization"));
  return true;
}

void RenderServer::get_healthz(const Request&, Response& res) {
  if (draining_) throw ApiError(503, "shutting_down", "the server is shutting down");
  send_json(res, 200, {{"status", "ok"}, {"queue_length", dispatcher_.queue_length()}, {"ranks", opt_.ranks}});
}

void RenderServer::get_web_asset(const Request& req, Response& res) {
  const WebAsset* a = find_web_asset(req.path);
  if (!a) throw ApiError(404, "not_found", "no file " + req.path.substr(0, 80) + " in the web page");
  // Revalidated on every load, so a rebuilt server's page is the one shown.
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Content-Type-Options", "nosniff");
  // The page may load and call only this server, whatever it is sent.
  res.set_header("Content-Security-Policy",
                 "default-src 'self'; img-src 'self' data:; object-src 'none'; base-uri 'none'; frame-ancestors 'none'");
  res.status = 200;
  res.set_content(a->body.data(), a->body.size(), std::string(a->content_type).c_str());
}

void RenderServer::get_metrics(const Request&, Response& res) {
  res.set_content(metrics_.prometheus_text(dispatcher_.queue_length(), prepared_.stats(),
                                           {http_->open_connections(), http_->refused_connections()}),
                  "text/plain; version=0.0.4");
}

int RenderServer::bind() {
  // A client that hangs up while its answer is written must not kill the
  // process: cpp-httplib 0.11.4 sends without MSG_NOSIGNAL.
  std::signal(SIGPIPE, SIG_IGN);
  const int p = opt_.port == 0 ? http_->bind_to_any_port(opt_.host) : (http_->bind_to_port(opt_.host, opt_.port) ? opt_.port : -1);
  if (p <= 0) throw std::runtime_error("cannot listen on " + opt_.host + ":" + std::to_string(opt_.port));
  http_->raise_backlog(SOMAXCONN);
  port_ = p;
  return p;
}

void RenderServer::run() {
  if (port_ <= 0) throw std::logic_error("RenderServer::run before bind");
  running_ = true;
  if (!draining_) http_->listen_after_bind();
  running_ = false;
}

bool RenderServer::shutdown(std::chrono::milliseconds grace) {
  std::lock_guard lock(shutdown_mu_);
  if (shut_down_) return !running_;
  shut_down_ = true;
  draining_ = true;  // new work is refused from here on
  // run() may be between its start and cpp-httplib's listen loop; stop()
  // only reaches a running loop, so wait (boundedly) for it.
  for (int i = 0; i < 2000 && running_ && !http_->is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  dispatcher_.shutdown(opt_.on_shutdown);  // waiting requests see their jobs end
  http_->stop_serving();
  const auto end = Clock::now() + grace;
  while (running_ && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return !running_;
}

namespace {

JobMeta new_job_meta(JobStore& store, const JobOptions& options, bool durable, const std::string& batch_id) {
  JobMeta meta;
  meta.id = store.new_id('j');
  meta.batch = batch_id;
  meta.seq = store.next_seq();
  meta.priority = options.priority;
  meta.max_attempts = options.max_attempts;
  meta.created_at = unix_now();
  meta.durable = durable && store.durable();
  return meta;
}

}  // namespace

std::shared_ptr<Job> RenderServer::make_job(RenderRequest request, bool durable, const std::string& batch_id) {
  JobMeta meta = new_job_meta(store_, request.options, durable, batch_id);
  return std::make_shared<Job>(std::move(meta), std::move(request), &metrics_, store_.data_dir());
}

std::shared_ptr<Job> RenderServer::make_job(const CheckedRequest& request, bool durable, const std::string& batch_id) {
  return std::make_shared<Job>(new_job_meta(store_, request.options, durable, batch_id), request, &metrics_, store_.data_dir());
}

void RenderServer::accept(const std::vector<std::shared_ptr<Job>>& jobs, const std::vector<Json>& requests,
                          const std::shared_ptr<Batch>& batch) {
  const ApiError full(503, "queue_full",
                      "the job queue is full (" + std::to_string(opt_.max_queue) + " jobs, --max-queue): retry later");
  const ApiError stopping(503, "shutting_down", "the server is shutting down");
  if (draining_) throw stopping;
  if (!dispatcher_.has_room(jobs.size())) throw full;  // before the durable write, which costs an fsync
  try {
    store_.add(jobs, requests, batch);
  } catch (const StoreError& e) {
    throw ApiError(503, "storage", std::string("the job could not be stored: ") + e.what());
  }
  const Dispatcher::Submit s = dispatcher_.submit(jobs);
  if (s == Dispatcher::Submit::Ok) return;
  store_.remove(jobs);  // another request took the room meanwhile, or the server began to stop
  throw s == Dispatcher::Submit::QueueFull ? full : stopping;
}

std::shared_ptr<Job> RenderServer::find_job(const Request& req) const {
  const std::string id = req.matches[1];
  auto job = store_.job(id);
  if (!job) throw ApiError(404, "not_found", "no job '" + id + "' (finished jobs are kept for a while only)", "id");
  return job;
}

void RenderServer::get_scenes(const Request&, Response& res) {
  nlohmann::json list = nlohmann::json::array();
  for (const SceneEntry& e : scenes_.list()) list.push_back({{"name", e.name}, {"file", e.file}, {"bytes", e.bytes}});
  send_json(res, 200, {{"scenes", list}});
}

void RenderServer::post_render(const Request& req, const std::string& text, Response& res) {
  const Json body = parse_json_body(text);
  // A synchronous render is not stored durably: its answer is the image,
  // and no client would wait for it after a restart.
  auto job = make_job(parse_render_request(body, scenes_, prepared_, opt_), /*durable=*/false);
  accept({job}, {Json()});
  // Wait for the job; if the client goes away meanwhile, cancel it so the
  // dispatcher moves on.
  const ConnectionStream* peer = ConnectionStream::current();
  JobState s = job->state();
  while (!is_final(s = job->wait(std::chrono::milliseconds(20)))) {
    if (peer && peer->peer_closed()) {
      dispatcher_.cancel(job);
      res.set_header("Connection", "close");
      send_error(res, ApiError(499, "client_closed", "the client closed the connection; the job was cancelled"));
      return;
    }
  }
  res.set_header("X-Tessera-Job", job->id());
  if (s == JobState::Failed) {
    const nlohmann::json err = job->status_json()["error"];
    const std::string code = err["code"].get<std::string>();
    throw ApiError(code == "render_failed" ? 500 : 422, code, err["message"].get<std::string>());
  }
  if (s == JobState::Cancelled) {
    if (draining_) throw ApiError(503, "shutting_down", "the job was cancelled: the server is shutting down");
    throw ApiError(409, "cancelled", "the job was cancelled (DELETE " + job_url(job->id()) + ")");
  }
  const nlohmann::json stats = job->stats();
  res.set_header("X-Tessera-Stats", stats_header(stats));
  if (wants_png(req)) {
    const Bytes png = job->preview_png();
    res.status = 200;
    res.set_content(reinterpret_cast<const char*>(png->data()), png->size(), "image/png");
    return;
  }
  const Bytes exr = job->exr();
  if (wants_json(req)) {
    send_json(res, 200, {{"id", job->id()}, {"stats", stats}, {"image_exr_base64", base64_encode(exr->data(), exr->size())}});
    return;
  }
  res.status = 200;
  res.set_content(reinterpret_cast<const char*>(exr->data()), exr->size(), kExrType);
}

void RenderServer::post_job(const Request&, const std::string& text, Response& res) {
  const Json body = parse_json_body(text);
  const CheckedRequest request = check_render_request(body, scenes_, prepared_, opt_);
  auto job = make_job(request, /*durable=*/true);
  const Json stored = stored_request(request);
  accept({job}, {stored});
  res.set_header("Location", job_url(job->id()));
  send_json(res, 202, job_links(*job));
}

void RenderServer::get_job(const Request& req, Response& res) { send_json(res, 200, find_job(req)->status_json()); }

void RenderServer::get_jobs(const Request& req, Response& res) {
  JobFilter f;
  if (req.has_param("state")) {
    const std::string v = req.get_param_value("state");
    f.state = parse_state(v);
    if (!f.state)
      throw ApiError(422, "invalid", "state: expected queued, running, done, failed or cancelled, got '" + v.substr(0, 40) + "'",
                     "state");
  }
  if (req.has_param("batch")) {
    f.batch = req.get_param_value("batch");
    if (f.batch.empty() || f.batch.size() > 40) throw ApiError(422, "invalid", "batch: expected a batch id", "batch");
  }
  f.limit = size_t(query_integer(req, "limit", 1, 1000, 100));
  if (req.has_param("after")) f.before = query_integer(req, "after", 1, int64_t(1) << 62, 0);
  bool more = false;
  const std::vector<std::shared_ptr<Job>> jobs = store_.list(f, &more);
  nlohmann::json list = nlohmann::json::array();
  for (const auto& j : jobs) list.push_back(j->status_json());
  // The cursor is the last job's acceptance number: stable while jobs come and go.
  const nlohmann::json next = more && !jobs.empty() ? nlohmann::json(std::to_string(jobs.back()->seq())) : nlohmann::json(nullptr);
  send_json(res, 200, {{"jobs", list}, {"next", next}});
}

void RenderServer::patch_job(const Request& req, const std::string& text, Response& res) {
  auto job = find_job(req);
  const Json body = parse_json_body(text);
  if (!body.is_object()) throw ApiError(422, "invalid", "body: expected {\"priority\": n}", {});
  for (const auto& [k, v] : body.items()) {
    (void)v;
    if (k != "priority") throw ApiError(422, "invalid", k + ": unknown key (a job's priority is all that changes)", k);
  }
  if (!body.contains("priority")) throw ApiError(422, "invalid", "priority: required", "priority");
  JobOptions o;
  parse_job_options(body, o);
  if (!dispatcher_.reprioritize(job, o.priority))
    throw ApiError(409, "not_queued", "job " + job->id() + " is " + state_name(job->state()) + ": only a queued job's priority changes", "id");
  send_json(res, 200, job->status_json());
}

void RenderServer::get_job_events(const Request& req, Response& res) {
  auto job = find_job(req);
  res.set_header("Cache-Control", "no-store");
  struct Stream {
    uint64_t seen = 0;
    bool started = false;
    std::string state;
    uint64_t passes = 0;
    Clock::time_point last_progress{};
    Clock::time_point last_write = Clock::now();
  };
  auto st = std::make_shared<Stream>();
  // One call per event: waits (a fifth of a second at most) for the job to
  // change, then writes what changed. A quiet second writes a comment line
  // instead, so a client that went away is noticed within a second and costs
  // nothing after.
  res.set_chunked_content_provider("text/event-stream", [this, job, st](size_t, httplib::DataSink& sink) {
    if (st->started) {
      // Short waits, so a stopping server ends the stream at once.
      const uint64_t now = job->wait_change(st->seen, std::chrono::milliseconds(200));
      if (draining_) {
        sink.done();
        return true;
      }
      if (now == st->seen) {
        if (Clock::now() < st->last_write + std::chrono::seconds(1)) return true;
        st->last_write = Clock::now();
        return sink.write(": keep-alive\n\n", 14);
      }
      // At most ten progress events a second: wait out the rest of 100 ms, then report the latest.
      const auto due = st->last_progress + std::chrono::milliseconds(100);
      if (Clock::now() < due) std::this_thread::sleep_until(due);
    }
    st->seen = job->changes();
    const nlohmann::json status = job->status_json();
    const std::string state = status["state"].get<std::string>();
    const uint64_t passes = status["passes"].get<uint64_t>();
    const char* name = !st->started || state != st->state ? "state" : passes != st->passes ? "pass" : "progress";
    st->started = true;
    st->state = state;
    st->passes = passes;
    if (std::string_view(name) == "progress") st->last_progress = Clock::now();
    const std::string ev = sse_event(name, status);
    st->last_write = Clock::now();
    if (!sink.write(ev.data(), ev.size())) return false;
    if (const std::optional<JobState> s = parse_state(state); s && is_final(*s)) sink.done();
    return true;
  });
}

void RenderServer::delete_job(const Request& req, Response& res) {
  auto job = find_job(req);
  if (!dispatcher_.cancel(job))
    throw ApiError(409, "finished", "job " + job->id() + " already finished (" + state_name(job->state()) + ")", "id");
  send_json(res, 202, job->status_json());
}

void RenderServer::get_job_image(const Request& req, Response& res, bool png) {
  auto job = find_job(req);
  const JobState s = job->state();
  // preview.png shows a running job's tiles and passes so far too.
  const bool live = png && req.path.size() >= 12 && req.path.compare(req.path.size() - 12, 12, "/preview.png") == 0;
  const Bytes bytes = s == JobState::Done || (live && s == JobState::Running) ? (png ? job->preview_png() : job->exr()) : nullptr;
  if (!bytes)
    throw ApiError(409, is_final(s) ? "no_image" : "not_ready",
                   "job " + job->id() + " is " + state_name(s) + (is_final(s) ? ": it has no image" : ": the image is not ready yet"), "id");
  if (live && s != JobState::Done) res.set_header("Cache-Control", "no-store");
  if (!png) res.set_header("X-Tessera-Stats", stats_header(job->stats()));
  res.status = 200;
  res.set_content(reinterpret_cast<const char*>(bytes->data()), bytes->size(), png ? "image/png" : kExrType);
}

void RenderServer::post_batch(const Request&, const std::string& text, Response& res) {
  const Json body = parse_json_body(text);
  std::vector<BatchEntry> entries = parse_batch(body, scenes_, prepared_, opt_);
  auto batch = std::make_shared<Batch>();
  batch->id = store_.new_id('b');
  batch->seq = store_.next_seq();
  batch->created_at = unix_now();
  std::vector<std::shared_ptr<Job>> jobs;
  std::vector<Json> stored;
  for (BatchEntry& e : entries) {
    stored.push_back(stored_request(e.request));
    jobs.push_back(make_job(e.request, /*durable=*/true, batch->id));
    batch->job_ids.push_back(jobs.back()->id());
    batch->labels.push_back(std::move(e.label));
  }
  accept(jobs, stored, batch);
  nlohmann::json links = nlohmann::json::array();
  for (const auto& j : jobs) links.push_back(job_links(*j));
  res.set_header("Location", "/v1/batches/" + batch->id);
  send_json(res, 202, {{"id", batch->id}, {"status_url", "/v1/batches/" + batch->id}, {"jobs", links}});
}

void RenderServer::delete_batch(const Request& req, Response& res) {
  const std::string id = req.matches[1];
  auto batch = store_.batch(id);
  if (!batch) throw ApiError(404, "not_found", "no batch '" + id + "'", "id");
  for (const std::string& job_id : batch->job_ids)
    if (auto job = store_.job(job_id); job && !is_final(job->state())) dispatcher_.cancel(job);
  send_json(res, 202, batch_report(*batch, store_));
}

void RenderServer::get_batch(const Request& req, Response& res) {
  const std::string id = req.matches[1];
  auto batch = store_.batch(id);
  if (!batch) throw ApiError(404, "not_found", "no batch '" + id + "'", "id");
  send_json(res, 200, batch_report(*batch, store_));
}

}  // namespace tessera::server

#pragma once
/// The client commands' side of the HTTP API: JSON in and out of one
/// server, and the API's answers turned into the CLI's errors: a 4xx is the
/// input's fault (InputError: exit code 2), a 5xx, an unreachable server or
/// an answer that is not the API's is not (std::runtime_error: exit code 1).
/// Every message says which server, so a wrong --server is plain to see.
#include "tools/event_stream.h"
#include "tools/server_url.h"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace tessera::cli {

class ApiClient {
 public:
  explicit ApiClient(ServerUrl url);

  [[nodiscard]] const ServerUrl& url() const { return url_; }
  /// GET of a JSON document.
  [[nodiscard]] nlohmann::json get(const std::string& path);
  /// POST of a JSON body (its text, so the caller keeps its key order: a
  /// sweep's axes are ordered); the JSON answer (202 Accepted and 200 alike).
  [[nodiscard]] nlohmann::json post(const std::string& path, const std::string& body);
  /// GET of bytes (an image).
  [[nodiscard]] std::string download(const std::string& path);

  enum class StreamEnd {
    Stopped,   ///< `on_event` asked to stop
    Closed,    ///< the server ended the stream
    Broken,    ///< it stalled or the connection broke (a read timeout, say)
    NoStream,  ///< 404: this server has no such stream
  };
  /// GET of a text/event-stream, each event to `on_event` as it arrives;
  /// `on_event` returns false to stop. Other errors throw as above.
  StreamEnd stream(const std::string& path, const std::function<bool(const ServerEvent&)>& on_event);

 private:
  /// Throws the error an answer (or its absence) stands for.
  [[noreturn]] void fail(const httplib::Result& r, const std::string& what) const;
  [[noreturn]] void fail(int status, const std::string& body, const std::string& what) const;

  ServerUrl url_;
  httplib::Client http_;
};

}  // namespace tessera::cli

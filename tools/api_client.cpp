#include "tools/api_client.h"

#include "core/input_error.h"

#include <cstdlib>
#include <stdexcept>

namespace tessera::cli {
namespace {

std::string reason(httplib::Error e) {
  switch (e) {
    case httplib::Error::Connection: return "connection refused or no route to it";
    case httplib::Error::ConnectionTimeout: return "the connection timed out";
    case httplib::Error::Read: return "no answer";
    case httplib::Error::Write: return "the connection broke while sending";
    case httplib::Error::SSLConnection: return "the TLS handshake failed";
    case httplib::Error::SSLServerVerification: return "its certificate was not accepted";
    default: return httplib::to_string(e);
  }
}

bool unreachable(httplib::Error e) {
  return e == httplib::Error::Connection || e == httplib::Error::ConnectionTimeout ||
         e == httplib::Error::SSLConnection || e == httplib::Error::SSLServerVerification;
}

InputError::Kind kind_of(int status) {
  if (status == 400) return InputError::Kind::Malformed;
  if (status == 403) return InputError::Kind::Forbidden;
  if (status == 404) return InputError::Kind::NotFound;
  return InputError::Kind::Invalid;
}

}  // namespace

ApiClient::ApiClient(ServerUrl url) : url_(std::move(url)), http_(url_.text()) {
  http_.set_connection_timeout(5, 0);
  http_.set_read_timeout(60, 0);  // a long render is waited for by polling or a stream, never one read
  http_.set_write_timeout(60, 0);
  // A server started with --token-file wants one of its tokens.
  if (const char* token = std::getenv("TESSERA_TOKEN"); token && *token) http_.set_bearer_token_auth(token);
}

void ApiClient::fail(const httplib::Result& r, const std::string& what) const {
  if (r) fail(r->status, r->body, what);
  if (unreachable(r.error()))
    throw std::runtime_error("cannot reach the server at " + url_.text() + " (" + reason(r.error()) +
                             "): is `tessera serve` running there? (--server URL or TESSERA_SERVER names another)");
  throw std::runtime_error(what + ": " + reason(r.error()) + " from the server at " + url_.text());
}

void ApiClient::fail(int status, const std::string& body, const std::string& what) const {
  const nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
  const bool api_error = j.is_object() && j.contains("error") && j["error"].is_object();
  const std::string message = api_error ? j["error"].value("message", "") : "";
  const std::string code = api_error ? j["error"].value("code", "") : "";
  if (message.empty())
    throw std::runtime_error(what + ": HTTP " + std::to_string(status) + " from " + url_.text() +
                             ", not an answer of the Tessera API");
  const std::string text = message + " (HTTP " + std::to_string(status) + " " + code + " from " + url_.text() + ")";
  if (status >= 400 && status < 500) throw InputError(kind_of(status), "", text);
  throw std::runtime_error(text);
}

nlohmann::json ApiClient::get(const std::string& path) {
  const httplib::Result r = http_.Get(path, {{"Accept", "application/json"}});
  if (!r || r->status != 200) fail(r, "GET " + path);
  nlohmann::json j = nlohmann::json::parse(r->body, nullptr, false);
  if (j.is_discarded()) throw std::runtime_error("GET " + path + ": the server at " + url_.text() + " sent no JSON");
  return j;
}

nlohmann::json ApiClient::post(const std::string& path, const std::string& body) {
  const httplib::Result r = http_.Post(path, {{"Accept", "application/json"}}, body, "application/json");
  if (!r || (r->status != 200 && r->status != 202)) fail(r, "POST " + path);
  nlohmann::json j = nlohmann::json::parse(r->body, nullptr, false);
  if (j.is_discarded()) throw std::runtime_error("POST " + path + ": the server at " + url_.text() + " sent no JSON");
  return j;
}

std::string ApiClient::download(const std::string& path) {
  const httplib::Result r = http_.Get(path);
  if (!r || r->status != 200) fail(r, "GET " + path);
  return r->body;
}

ApiClient::StreamEnd ApiClient::stream(const std::string& path, const std::function<bool(const ServerEvent&)>& on_event) {
  EventStreamParser parser;
  int status = 0;
  std::string error_body;  // the body of an answer that is no stream
  bool stopped = false;
  const httplib::Result r = http_.Get(
      path, {{"Accept", "text/event-stream"}},
      [&](const httplib::Response& res) {
        status = res.status;
        return true;
      },
      [&](const char* data, size_t size) {
        if (status != 200) {
          error_body.append(data, size);
          return error_body.size() < (1u << 20);
        }
        for (const ServerEvent& e : parser.feed(data, size))
          if (!on_event(e)) {
            stopped = true;
            return false;
          }
        return true;
      });
  if (stopped) return StreamEnd::Stopped;
  if (status == 404) return StreamEnd::NoStream;
  if (status != 0 && status != 200) fail(status, error_body, "GET " + path);
  if (!r) {
    if (status == 0 && unreachable(r.error())) fail(r, "GET " + path);
    return StreamEnd::Broken;
  }
  return StreamEnd::Closed;
}

}  // namespace tessera::cli

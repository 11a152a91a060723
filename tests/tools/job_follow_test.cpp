// Following a job: through its event stream when the server has one (a
// stand-in server here, sending what the API describes), by polling when it
// has none, and from the status again when a stream ends early.
#include "tools/job_follow.h"

#include "core/input_error.h"
#include "support/stand_in_server.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <atomic>

namespace tessera::cli {
namespace {

nlohmann::json status(const std::string& state, double progress) {
  return {{"id", "j1"}, {"state", state}, {"progress", progress}};
}

std::string event(const std::string& name, const nlohmann::json& data) {
  return "event: " + name + "\ndata: " + data.dump() + "\n\n";
}

/// A stand-in server and a client of it.
struct StandIn : test::StandInServer {
  [[nodiscard]] ApiClient client() const { return ApiClient(parse_server_url(url(), "test")); }
};

TEST(JobFollow, TheEventStreamIsFollowedToTheFinalState) {
  StandIn s;
  std::atomic<int> status_gets{0};
  s.server().Get("/v1/jobs/j1/events", [](const httplib::Request&, httplib::Response& res) {
    res.set_chunked_content_provider("text/event-stream", [](size_t, httplib::DataSink& sink) {
      for (const std::string& e : {event("state", status("queued", 0.0)), std::string(": keep-alive\n\n"),
                                   event("progress", status("running", 0.25)), event("pass", status("running", 0.5)),
                                   event("state", status("done", 1.0))})
        sink.write(e.data(), e.size());
      sink.done();
      return true;
    });
  });
  s.server().Get("/v1/jobs/j1", [&](const httplib::Request&, httplib::Response& res) {
    ++status_gets;
    res.set_content(status("done", 1.0).dump(), "application/json");
  });
  ApiClient api = s.client();
  std::vector<std::string> seen;
  const nlohmann::json last = follow_job(api, "j1", [&](const nlohmann::json& st) {
    seen.push_back(st["state"].get<std::string>() + " " + std::to_string(st["progress"].get<double>()));
  });
  EXPECT_EQ(last["state"], "done");
  const std::vector<std::string> want = {"queued 0.000000", "running 0.250000", "running 0.500000", "done 1.000000"};
  EXPECT_EQ(seen, want);
  EXPECT_EQ(status_gets.load(), 0);  // the stream told everything
}

TEST(JobFollow, WithoutAStreamTheStatusIsPolled) {
  StandIn s;
  std::atomic<int> gets{0};
  s.server().Get("/v1/jobs/j1", [&](const httplib::Request&, httplib::Response& res) {
    const int n = ++gets;
    res.set_content((n < 3 ? status("running", 0.3 * n) : status("done", 1.0)).dump(), "application/json");
  });
  ApiClient api = s.client();  // GET /v1/jobs/j1/events: 404, no such route
  int calls = 0;
  const nlohmann::json last = follow_job(api, "j1", [&](const nlohmann::json&) { ++calls; });
  EXPECT_EQ(last["state"], "done");
  EXPECT_EQ(gets.load(), 3);
  EXPECT_EQ(calls, 3);
}

TEST(JobFollow, AStreamThatEndsEarlyIsPickedUpFromTheStatus) {
  StandIn s;
  std::atomic<int> streams{0}, gets{0};
  s.server().Get("/v1/jobs/j1/events", [&](const httplib::Request&, httplib::Response& res) {
    const int n = ++streams;
    // The first stream stops while the job runs; the second one sees it end.
    res.set_content(n == 1 ? event("state", status("running", 0.5)) : event("state", status("done", 1.0)),
                    "text/event-stream");
  });
  s.server().Get("/v1/jobs/j1", [&](const httplib::Request&, httplib::Response& res) {
    ++gets;
    res.set_content(status("running", 0.6).dump(), "application/json");
  });
  ApiClient api = s.client();
  const nlohmann::json last = follow_job(api, "j1", [](const nlohmann::json&) {});
  EXPECT_EQ(last["state"], "done");
  EXPECT_EQ(streams.load(), 2);
  EXPECT_EQ(gets.load(), 1);
}

TEST(JobFollow, AFailingServerIsAnErrorNotAWait) {
  StandIn s;
  s.server().Get("/v1/jobs/j1", [](const httplib::Request&, httplib::Response& res) {
    res.status = 503;
    res.set_content(R"({"error": {"code": "shutting_down", "message": "the server is shutting down", "field": null}})",
                    "application/json");
  });
  ApiClient api = s.client();
  try {
    (void)follow_job(api, "j1", [](const nlohmann::json&) {});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the server is shutting down (HTTP 503 shutting_down"), std::string::npos) << e.what();
    EXPECT_EQ(dynamic_cast<const InputError*>(&e), nullptr) << "a 5xx is no input error (exit code 1, not 2)";
  }
}

}  // namespace
}  // namespace tessera::cli

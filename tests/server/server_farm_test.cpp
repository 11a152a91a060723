// The job API a render farm uses, against a server with a data directory:
// listing and paging, priorities, retries, batch cancel, live progress,
// events, previews of running jobs, retention and restarts.
#include "server/job_database.h"
#include "support/server_fixture.h"
#include "support/temp_dir.h"

#include <algorithm>
#include <map>

namespace tessera::test {
namespace {

using nlohmann::json;

server::ServerOptions durable_options(const TempDir& dir) {
  server::ServerOptions o = test_options();
  o.data_dir = (dir / "data").string();
  return o;
}

/// A job that runs for about `seconds` whatever the machine: progressive
/// passes until the time limit.
json timed_body(double seconds, int size = 32) {
  json cfg = tiny_config(size);
  cfg["time_limit_s"] = seconds;
  return render_body(inline_box(), cfg);
}

std::string submit(const TestServer& s, const json& body) {
  auto c = s.client();
  auto r = post_json(c, "/v1/jobs", body);
  if (!r || r->status != 202) {
    ADD_FAILURE() << "submit: " << (r ? std::to_string(r->status) + " " + r->body : "no answer");
    return "";
  }
  return json_of(r)["id"].get<std::string>();
}

json status_of(const TestServer& s, const std::string& id) {
  auto c = s.client();
  return json_of(c.Get(("/v1/jobs/" + id).c_str()));
}

/// Polls until `pred(status)` holds or 30 s pass.
template <typename P>
json wait_until(const TestServer& s, const std::string& id, P pred) {
  json st;
  for (int i = 0; i < 3000; ++i) {
    st = status_of(s, id);
    if (pred(st)) return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ADD_FAILURE() << "job " << id << " never reached the state waited for; last " << st.dump();
  return st;
}

json list(const TestServer& s, const std::string& query) {
  auto c = s.client();
  auto r = c.Get(("/v1/jobs" + query).c_str());
  EXPECT_TRUE(r);
  if (!r) return nullptr;
  EXPECT_EQ(r->status, 200) << r->body;
  return json_of(r);
}

std::vector<std::string> ids_of(const json& listing) {
  std::vector<std::string> ids;
  for (const auto& j : listing["jobs"]) ids.push_back(j["id"].get<std::string>());
  return ids;
}

TEST(ServerFarm, ListingIsNewestFirstWithACursor) {
  TempDir dir;
  TestServer s(durable_options(dir));
  std::vector<std::string> ids;
  for (int i = 0; i < 5; ++i) ids.push_back(submit(s, render_body(inline_box())));
  for (const auto& id : ids) EXPECT_EQ(wait_job(s, id)["state"], "done");

  const json p1 = list(s, "?limit=2");
  EXPECT_EQ(ids_of(p1), (std::vector<std::string>{ids[4], ids[3]}));
  ASSERT_TRUE(p1["next"].is_string());
  const json p2 = list(s, "?limit=2&after=" + p1["next"].get<std::string>());
  EXPECT_EQ(ids_of(p2), (std::vector<std::string>{ids[2], ids[1]}));
  const json p3 = list(s, "?limit=2&after=" + p2["next"].get<std::string>());
  EXPECT_EQ(ids_of(p3), (std::vector<std::string>{ids[0]}));
  EXPECT_TRUE(p3["next"].is_null());
  EXPECT_EQ(list(s, "?state=done")["jobs"].size(), 5u);
  EXPECT_EQ(list(s, "?state=queued")["jobs"].size(), 0u);
  const json one = list(s, "?limit=1")["jobs"][0];
  for (const char* k : {"created_at", "started_at", "finished_at"}) EXPECT_TRUE(one[k].is_number()) << k;
  EXPECT_LE(one["created_at"].get<double>(), one["started_at"].get<double>());
  EXPECT_EQ(one["width"], 16);
  EXPECT_EQ(one["spp"], 1);
}

TEST(ServerFarm, ListingValuesOutOfRangeAre422NamingTheField) {
  TempDir dir;
  TestServer s(durable_options(dir));
  auto c = s.client();
  for (const auto& [query, field] : std::vector<std::pair<std::string, std::string>>{
           {"?limit=0", "limit"}, {"?limit=1001", "limit"}, {"?limit=ten", "limit"}, {"?after=-3", "after"},
           {"?after=", "after"}, {"?state=sleeping", "state"}}) {
    auto r = c.Get(("/v1/jobs" + query).c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 422) << query << " " << r->body;
    EXPECT_EQ(error_field(r), field) << query;
  }
}

TEST(ServerFarm, HigherPriorityRunsFirstFifoWithinOne) {
  TempDir dir;
  TestServer s(durable_options(dir));
  const std::string blocker = submit(s, timed_body(1.0));
  wait_until(s, blocker, [](const json& st) { return st["state"] == "running"; });
  json low = render_body(inline_box()), high = low, mid = low;
  low["priority"] = -5;
  high["priority"] = 10;
  const std::string l = submit(s, low), m1 = submit(s, mid), h = submit(s, high), m2 = submit(s, mid);
  const std::string bumped = submit(s, low);
  auto c = s.client();
  auto p = c.Patch(("/v1/jobs/" + bumped).c_str(), json{{"priority", 50}}.dump(), "application/json");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->status, 200) << p->body;
  EXPECT_EQ(json_of(p)["priority"], 50);
  std::map<double, std::string> by_start;
  for (const auto& id : {l, m1, h, m2, bumped}) {
    const json st = wait_job(s, id);
    ASSERT_EQ(st["state"], "done") << st.dump();
    by_start[st["started_at"].get<double>()] = id;
  }
  std::vector<std::string> order;
  for (const auto& [t, id] : by_start) order.push_back(id);
  EXPECT_EQ(order, (std::vector<std::string>{bumped, h, m1, m2, l}));
}

TEST(ServerFarm, PriorityChangesOnlyWhileQueuedAndInRange) {
  TempDir dir;
  TestServer s(durable_options(dir));
  const std::string id = submit(s, render_body(inline_box()));
  ASSERT_EQ(wait_job(s, id)["state"], "done");
  auto c = s.client();
  auto done = c.Patch(("/v1/jobs/" + id).c_str(), json{{"priority", 5}}.dump(), "application/json");
  ASSERT_TRUE(done);
  EXPECT_EQ(done->status, 409) << done->body;
  for (const json& bad : {json{{"priority", 101}}, json{{"priority", -101}}, json{{"priority", 1.5}}, json{{"priority", "high"}}}) {
    auto r = c.Patch(("/v1/jobs/" + id).c_str(), bad.dump(), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 422) << bad.dump() << " " << r->body;
    EXPECT_EQ(error_field(r), "priority");
  }
  json body = render_body(inline_box());
  body["priority"] = 1000;
  auto r = post_json(c, "/v1/jobs", body);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_EQ(error_field(r), "priority");
}

TEST(ServerFarm, FailedImageWritesAreRetriedUpToMaxAttempts) {
  TempDir dir;
  TestServer s(durable_options(dir));
  // The images folder replaced by a file: every image write fails, as on a
  // full or broken disk (and as root, where permissions would not stop it).
  const auto images = dir / "data/images";
  std::filesystem::remove_all(images);
  std::ofstream(images) << "x";
  json body = render_body(inline_box());
  body["max_attempts"] = 3;
  const std::string id = submit(s, body);
  const json st = wait_job(s, id);
  EXPECT_EQ(st["state"], "failed") << st.dump();
  EXPECT_EQ(st["attempts"], 3);
  EXPECT_EQ(st["error"]["code"], "render_failed");
  EXPECT_NE(st["error"]["message"].get<std::string>().find("cannot write"), std::string::npos) << st.dump();
  // Once the disk is back, jobs render and store again.
  std::filesystem::remove(images);
  std::filesystem::create_directory(images);
  const std::string ok = submit(s, render_body(inline_box()));
  EXPECT_EQ(wait_job(s, ok)["state"], "done");
  EXPECT_TRUE(std::filesystem::exists(images / (ok + ".exr")));
}

TEST(ServerFarm, DeletingABatchCancelsItsUnfinishedJobs) {
  TempDir dir;
  TestServer s(durable_options(dir));
  auto c = s.client();
  const json batch = {{"jobs", json::array({timed_body(1.0), timed_body(1.0), timed_body(1.0)})}};
  auto r = post_json(c, "/v1/batches", batch);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const std::string id = json_of(r)["id"].get<std::string>();
  auto d = c.Delete(("/v1/batches/" + id).c_str());
  ASSERT_TRUE(d);
  EXPECT_EQ(d->status, 202) << d->body;
  const json accepted = json_of(r);
  ASSERT_EQ(accepted["jobs"].size(), 3u);
  for (const auto& j : accepted["jobs"]) EXPECT_EQ(wait_job(s, j["id"].get<std::string>())["state"], "cancelled");
  EXPECT_EQ(list(s, "?batch=" + id)["jobs"].size(), 3u);
}

struct Event {
  std::string name;
  json data;
};

std::vector<Event> read_events(const TestServer& s, const std::string& id) {
  auto c = s.client(30);
  std::string text;
  auto r = c.Get(("/v1/jobs/" + id + "/events").c_str(), [&](const char* data, size_t len) {
    text.append(data, len);
    return true;
  });
  EXPECT_TRUE(r);
  if (r) {
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(r->get_header_value("Content-Type"), "text/event-stream");
  }
  std::vector<Event> events;
  size_t pos = 0;
  while ((pos = text.find("event: ", pos)) != std::string::npos) {
    const size_t nl = text.find('\n', pos);
    const size_t data = text.find("data: ", nl);
    const size_t end = text.find("\n\n", data);
    events.push_back({text.substr(pos + 7, nl - pos - 7), json::parse(text.substr(data + 6, end - data - 6))});
    pos = end;
  }
  return events;
}

TEST(ServerFarm, EventsStreamStateProgressAndPassesToTheEnd) {
  TempDir dir;
  TestServer s(durable_options(dir));
  const std::string id = submit(s, timed_body(0.6));
  const std::vector<Event> ev = read_events(s, id);
  ASSERT_GE(ev.size(), 3u);
  EXPECT_EQ(ev.front().name, "state");
  EXPECT_EQ(ev.back().name, "state");
  EXPECT_EQ(ev.back().data["state"], "done");
  EXPECT_DOUBLE_EQ(ev.back().data["progress"].get<double>(), 1.0);
  size_t passes = 0;
  double last = 0.0;
  for (const Event& e : ev) {
    passes += e.name == "pass";
    const double p = e.data["progress"].get<double>();
    if (e.data["state"] == "running") {
      EXPECT_GE(p, last) << "progress went back";
      last = p;
    }
    EXPECT_LE(p, 1.0);
  }
  EXPECT_GE(passes, 1u);
}

TEST(ServerFarm, EventClientsThatHangUpFreeTheirThreads) {
  TempDir dir;
  server::ServerOptions o = durable_options(dir);
  o.http_threads = 2;
  TestServer s(o);
  const std::string id = submit(s, timed_body(12.0));
  wait_until(s, id, [](const json& j) { return j["state"] == "running"; });
  // Streams opened and dropped on both HTTP threads: each must let its
  // thread go once a write finds the client gone, not when the job ends.
  for (int i = 0; i < 4; ++i) {
    RawConnection raw(s.port());
    ASSERT_TRUE(raw.connected());
    ASSERT_TRUE(raw.send("GET /v1/jobs/" + id + "/events HTTP/1.1\r\nHost: x\r\n\r\n"));
    EXPECT_NE(raw.read_all(std::chrono::milliseconds(300)).find("event: state"), std::string::npos);
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto c = s.client(10);
  auto h = c.Get("/healthz");
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, 200);
  EXPECT_LT(waited, 6.0) << "the dropped streams held the HTTP threads";
  EXPECT_EQ(status_of(s, id)["state"], "running");
  auto d = c.Delete(("/v1/jobs/" + id).c_str());
  ASSERT_TRUE(d);
}

TEST(ServerFarm, ProgressOfATimedJobIsAgainstItsTimeLimit) {
  TempDir dir;
  TestServer s(durable_options(dir));
  const std::string id = submit(s, timed_body(2.0));
  // After its first pass a 2-second job is not nearly done.
  const json st = wait_until(s, id, [](const json& j) { return j["state"] != "queued" && j["passes"].get<int>() >= 1; });
  if (st["state"] == "running") {
    EXPECT_GT(st["progress"].get<double>(), 0.0);
    EXPECT_LT(st["progress"].get<double>(), 0.9) << st.dump();
  }
  EXPECT_EQ(wait_job(s, id)["progress"], 1.0);
}

TEST(ServerFarm, PreviewShowsARunningJobAndQueuedJobsHaveNone) {
  TempDir dir;
  TestServer s(durable_options(dir));
  const std::string running = submit(s, timed_body(1.5, 48));
  const std::string queued = submit(s, render_body(inline_box()));
  wait_until(s, running, [](const json& j) { return j["state"] == "running" && j["passes"].get<int>() >= 1; });
  auto c = s.client();
  auto q = c.Get(("/v1/jobs/" + queued + "/preview.png").c_str());
  ASSERT_TRUE(q);
  EXPECT_EQ(q->status, 409) << q->body;
  auto p = c.Get(("/v1/jobs/" + running + "/preview.png").c_str());
  ASSERT_TRUE(p);
  ASSERT_EQ(p->status, 200) << p->body;
  EXPECT_EQ(p->get_header_value("Content-Type"), "image/png");
  ASSERT_GT(p->body.size(), 24u);
  EXPECT_EQ(p->body.substr(1, 3), "PNG");
  const auto u32 = [&](size_t at) {
    return (uint32_t(uint8_t(p->body[at])) << 24) | (uint32_t(uint8_t(p->body[at + 1])) << 16) |
           (uint32_t(uint8_t(p->body[at + 2])) << 8) | uint32_t(uint8_t(p->body[at + 3]));
  };
  EXPECT_EQ(u32(16), 48u);  // IHDR width
  auto image = c.Get(("/v1/jobs/" + running + "/image.exr").c_str());
  ASSERT_TRUE(image);
  EXPECT_EQ(image->status, 409);  // the final image is for done jobs only
}

TEST(ServerFarm, OldFinishedJobsAreForgottenWithTheirImages) {
  TempDir dir;
  server::ServerOptions o = durable_options(dir);
  o.keep_jobs = 2;
  TestServer s(o);
  std::vector<std::string> ids;
  for (int i = 0; i < 4; ++i) {
    ids.push_back(submit(s, render_body(inline_box())));
    ASSERT_EQ(wait_job(s, ids.back())["state"], "done");
  }
  auto c = s.client();
  server::SqliteDb db((dir / "data/jobs.db").string());
  auto rows = [&] {
    server::Statement n(db, "SELECT count(*) FROM jobs");
    return n.step() ? n.int64(0) : -1;
  };
  // The dispatcher forgets right after a job's final state is visible, the
  // index first, then the files and rows: wait for all three (boundedly).
  for (int i = 0; i < 500 && (c.Get(("/v1/jobs/" + ids[1]).c_str())->status != 404 || rows() != 2 ||
                              std::filesystem::exists(dir / ("data/images/" + ids[1] + ".exr")));
       ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  for (int i = 0; i < 4; ++i) {
    auto r = c.Get(("/v1/jobs/" + ids[size_t(i)]).c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, i < 2 ? 404 : 200) << i;
    EXPECT_EQ(std::filesystem::exists(dir / ("data/images/" + ids[size_t(i)] + ".exr")), i >= 2) << i;
  }
  EXPECT_EQ(rows(), 2);
}

TEST(ServerFarm, ABatchReadBackKeepsItsSweepOrder) {
  TempDir dir;
  // Written as text: nlohmann::json would sort the sweep's keys before sending.
  const std::string body = R"({"scene": )" + inline_box().dump() + R"(, "config": )" + tiny_config().dump() +
                           R"(, "sweep": {"seed": [1, 2], "max_depth": [2]}})";
  std::string id;
  {
    TestServer a(durable_options(dir));
    auto c = a.client();
    auto r = c.Post("/v1/batches", body, "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    id = json_of(r)["id"].get<std::string>();
  }
  TestServer b(durable_options(dir));
  auto c = b.client();
  auto g = c.Get(("/v1/batches/" + id).c_str());
  ASSERT_TRUE(g);
  ASSERT_EQ(g->status, 200) << g->body;
  // The summary's columns in the order the sweep was written (seed before max_depth), not sorted.
  const std::string table = json_of(g)["summary"]["table"].get<std::string>();
  const std::string head = table.substr(0, table.find('\n'));
  ASSERT_NE(head.find("seed"), std::string::npos) << table;
  ASSERT_NE(head.find("max_depth"), std::string::npos) << table;
  EXPECT_LT(head.find("seed"), head.find("max_depth")) << table;
}

TEST(ServerFarm, RestartKeepsFinishedJobsAndRunsTheUnfinished) {
  TempDir dir;
  std::string done, blocker;
  std::vector<std::string> queued;
  std::string done_exr;
  {
    TestServer a(durable_options(dir));
    done = submit(a, render_body(inline_box(), tiny_config(16, 4)));
    ASSERT_EQ(wait_job(a, done)["state"], "done");
    auto c = a.client();
    done_exr = c.Get(("/v1/jobs/" + done + "/image.exr").c_str())->body;
    blocker = submit(a, timed_body(5.0));
    wait_until(a, blocker, [](const json& j) { return j["state"] == "running"; });
    for (int i = 0; i < 3; ++i) queued.push_back(submit(a, render_body(inline_box(), tiny_config(16, i + 1))));
  }  // a stopping server leaves its stored jobs queued (the running one too)
  TestServer b(durable_options(dir));
  const json d = status_of(b, done);
  EXPECT_EQ(d["state"], "done");
  auto c = b.client();
  auto exr = c.Get(("/v1/jobs/" + done + "/image.exr").c_str());
  ASSERT_TRUE(exr);
  EXPECT_EQ(exr->status, 200);
  EXPECT_EQ(exr->body, done_exr);
  EXPECT_TRUE(d["stats"].is_object());
  const json bl = wait_job(b, blocker, std::chrono::seconds(60));
  EXPECT_EQ(bl["state"], "done") << bl.dump();
  EXPECT_EQ(bl["attempts"], 1) << "an attempt the shutdown stopped is given back";
  for (const auto& id : queued) EXPECT_EQ(wait_job(b, id)["state"], "done") << id;
  EXPECT_EQ(list(b, "?state=done")["jobs"].size(), 5u);
}

}  // namespace
}  // namespace tessera::test

// Asynchronous jobs and batches: lifecycle, cancellation (DELETE and a
// client that hangs up), the thread × sampler sweep and its summary, a full queue.
#include "io/gltf_loader.h"
#include "scheduler/render_scene.h"
#include "support/server_fixture.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>

namespace tessera::test {
namespace {

/// The RGB codes of an 8-bit PNG (its bytes), read back with OpenImageIO.
std::vector<uint8_t> png_codes(const std::string& bytes, int width, int height) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("tessera_preview_" + std::to_string(getpid()) + ".png")).string();
  std::ofstream(path, std::ios::binary) << bytes;
  std::vector<uint8_t> rgb;
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (in) {
    EXPECT_EQ(std::string(in->format_name()), "png");
    EXPECT_EQ(in->spec().width, width);
    EXPECT_EQ(in->spec().height, height);
    EXPECT_GE(in->spec().nchannels, 3);
    rgb.resize(size_t(width) * size_t(height) * 3);
    EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, rgb.data()));
    in->close();
  }
  std::filesystem::remove(path);
  return rgb;
}

using namespace std::chrono_literals;

/// A render that takes many seconds (so it is still running when cancelled),
/// in small tiles (so it stops soon after).
nlohmann::json slow_body() {
  return render_body(named("cornell-bunny"),
                     {{"width", 256}, {"height", 256}, {"spp", {8, 8}}, {"tile_size", 8}, {"max_depth", 10}});
}

/// A job that renders progressive passes for about `seconds`, whatever the machine.
nlohmann::json timed_body(double seconds) {
  nlohmann::json cfg = tiny_config(32);
  cfg["time_limit_s"] = seconds;
  return render_body(inline_box(), cfg);
}

std::string id_of(const httplib::Result& r) {
  const nlohmann::json j = json_of(r);
  return j.is_object() && j.contains("id") ? j["id"].get<std::string>() : "";
}

/// Polls a job's status until its state is `state` (or 30 s pass).
nlohmann::json wait_state(const TestServer& s, const std::string& id, const std::string& state) {
  auto c = s.client();
  nlohmann::json st;
  for (int i = 0; i < 3000; ++i) {
    st = json_of(c.Get(("/v1/jobs/" + id).c_str()));
    if (st.is_object() && st["state"] == state) break;
    std::this_thread::sleep_for(10ms);
  }
  return st;
}

TEST(ServerJobs, LifecycleFromQueuedToDoneWithImageAndPreview) {
  TestServer s;
  auto c = s.client();
  auto r = post_json(c, "/v1/jobs", render_body(named("cornell-bunny"), tiny_config(24, 2)));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const nlohmann::json links = nlohmann::json::parse(r->body);
  const std::string id = links["id"];
  EXPECT_EQ(links["status_url"], "/v1/jobs/" + id);
  EXPECT_EQ(r->get_header_value("Location"), "/v1/jobs/" + id);

  const nlohmann::json st = wait_job(s, id);
  ASSERT_EQ(st["state"], "done") << st.dump();
  EXPECT_EQ(st["progress"], 1.0);
  EXPECT_EQ(st["stats"]["config"]["width"], 24);
  EXPECT_TRUE(st["error"].is_null());

  auto img = c.Get(links["image_url"].get<std::string>().c_str());
  ASSERT_TRUE(img);
  ASSERT_EQ(img->status, 200);
  const RgbImage exr = decode(img->body);
  ASSERT_EQ(exr.width, 24);
  ASSERT_EQ(exr.height, 24);
  // The job's image is the library's render of the same scene and config.
  {
    ArenaPool pool;
    const RenderResult lib = render_scene(pool, load_gltf_file(source_path("scenes/cornell-bunny.gltf")),
                                          RenderConfig::from_json(tiny_config(24, 2)));
    const std::vector<float> want = lib.film.rgb();
    ASSERT_EQ(exr.rgb.size(), want.size());
    size_t off = 0;
    for (size_t i = 0; i < want.size(); ++i) off += std::abs(exr.rgb[i] - want[i]) > 1e-6f * (std::abs(want[i]) + 1e-3f);
    EXPECT_EQ(off, 0u) << "values that differ from the library's render";
  }

  auto png = c.Get(links["preview_url"].get<std::string>().c_str());
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  // The preview is the EXR clamped to [0, 1] through the sRGB curve
  // (IEC 61966-2-1), 8 bits: every code within 1 of that.
  const std::vector<uint8_t> codes = png_codes(png->body, 24, 24);
  ASSERT_EQ(codes.size(), exr.rgb.size());
  int worst = 0;
  for (size_t i = 0; i < codes.size(); ++i) {
    const double v = std::clamp(double(exr.rgb[i]), 0.0, 1.0);
    const double srgb = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
    worst = std::max(worst, std::abs(int(codes[i]) - int(std::lround(255.0 * srgb))));
  }
  EXPECT_LE(worst, 1);

  // A finished job cannot be cancelled; an unknown one is not found.
  auto del = c.Delete(("/v1/jobs/" + id).c_str());
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 409);
  EXPECT_EQ(error_code(del), "finished");
  auto missing = c.Get("/v1/jobs/j0000000000000000");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(error_code(missing), "not_found");
}

TEST(ServerJobs, DeleteCancelsARunningJobWithinATileAndAQueuedOneAtOnce) {
  TestServer s;
  auto c = s.client();
  auto a = post_json(c, "/v1/jobs", slow_body());
  auto b = post_json(c, "/v1/jobs", slow_body());
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->status, 202);
  ASSERT_EQ(b->status, 202);
  const std::string ida = nlohmann::json::parse(a->body)["id"], idb = nlohmann::json::parse(b->body)["id"];

  // Wait until the first is running and has done some tiles.
  const auto end = std::chrono::steady_clock::now() + 30s;
  nlohmann::json st;
  while (std::chrono::steady_clock::now() < end) {
    st = nlohmann::json::parse(c.Get(("/v1/jobs/" + ida).c_str())->body);
    if (st["state"] == "running" && st["progress"].get<double>() > 0.0) break;
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(st["state"], "running");
  auto early = c.Get(("/v1/jobs/" + ida + "/image.exr").c_str());
  ASSERT_TRUE(early);
  EXPECT_EQ(early->status, 409);
  EXPECT_EQ(error_code(early), "not_ready");

  // The queued one is cancelled at once.
  auto db = c.Delete(("/v1/jobs/" + idb).c_str());
  ASSERT_TRUE(db);
  EXPECT_EQ(db->status, 202);
  EXPECT_EQ(nlohmann::json::parse(db->body)["state"], "cancelled");

  const auto t0 = std::chrono::steady_clock::now();
  auto da = c.Delete(("/v1/jobs/" + ida).c_str());
  ASSERT_TRUE(da);
  EXPECT_EQ(da->status, 202);
  const nlohmann::json fin = wait_job(s, ida, 10s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(fin["state"], "cancelled");
  EXPECT_TRUE(fin["stats"]["cancelled"].get<bool>());
  EXPECT_LT(fin["progress"].get<double>(), 1.0);
  // One 8x8 tile of 64 spp takes well under a second even under a sanitizer.
  EXPECT_LT(seconds, 5.0);
  auto img = c.Get(("/v1/jobs/" + ida + "/image.exr").c_str());
  ASSERT_TRUE(img);
  EXPECT_EQ(img->status, 409);
  EXPECT_EQ(error_code(img), "no_image");
  EXPECT_EQ(server_metric(s, "tessera_jobs{state=\"cancelled\"}"), 2.0);
  expect_still_serves(s);
}

TEST(ServerJobs, ClientThatHangsUpCancelsItsRender) {
  TestServer s;
  {
    auto c = s.client(/*read_timeout_s=*/1);  // gives up after a second and closes the socket
    auto r = post_json(c, "/v1/render", slow_body());
    EXPECT_FALSE(r) << "the slow render cannot have finished in a second";
  }
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < end && server_metric(s, "tessera_jobs{state=\"cancelled\"}") < 1.0)
    std::this_thread::sleep_for(20ms);
  EXPECT_EQ(server_metric(s, "tessera_jobs{state=\"cancelled\"}"), 1.0);
  EXPECT_EQ(server_metric(s, "tessera_jobs{state=\"running\"}"), 0.0);
  // The dispatcher is free again: a tiny render comes back promptly.
  const auto t0 = std::chrono::steady_clock::now();
  expect_still_serves(s);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
}

TEST(ServerJobs, ThreadAndSamplerSweepWithSummary) {
  TestServer s;
  auto c = s.client();
  // ordered_json: the sweep's keys go out in the order written here.
  const nlohmann::ordered_json body = {
      {"scene", {{"name", "cornell-bunny"}}},
      {"config", {{"width", 32}, {"height", 32}, {"spp", {2, 1}}, {"max_depth", 3}, {"tile_size", 8}}},
      {"sweep", {{"threads", {1, 2}}, {"sampler", {"halton-owen", "independent"}}}}};
  auto r = c.Post("/v1/batches", body.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const nlohmann::json b = nlohmann::json::parse(r->body);
  ASSERT_EQ(b["jobs"].size(), 4u);
  const std::string id = b["id"];
  for (const auto& j : b["jobs"]) EXPECT_EQ(wait_job(s, j["id"])["state"], "done");

  auto g = c.Get(("/v1/batches/" + id).c_str());
  ASSERT_TRUE(g);
  ASSERT_EQ(g->status, 200);
  const nlohmann::json rep = nlohmann::json::parse(g->body);
  EXPECT_EQ(rep["state"], "done");
  const auto& rows = rep["summary"]["rows"];
  ASSERT_EQ(rows.size(), 4u);
  // Written order, the last key fastest: (1, owen), (1, independent), (2, owen), (2, independent).
  const int threads[] = {1, 1, 2, 2};
  const char* samplers[] = {"halton-owen", "independent", "halton-owen", "independent"};
  // Speed-ups only within a sampler: each sampler's 1-thread job is its baseline.
  const size_t baseline[] = {0, 1, 0, 1};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(rows[i]["label"]["threads"], threads[i]);
    EXPECT_EQ(rows[i]["label"]["sampler"], samplers[i]);
    EXPECT_EQ(rep["jobs"][i]["stats"]["config"]["threads"], threads[i]);
    EXPECT_EQ(rep["jobs"][i]["stats"]["threads"], threads[i]);
    EXPECT_EQ(rep["jobs"][i]["stats"]["config"]["sampler"], samplers[i]);
    EXPECT_EQ(rows[i]["scene"], "cornell-bunny");
    EXPECT_EQ(rows[i]["width"], 32);
    EXPECT_EQ(rows[i]["height"], 32);
    EXPECT_EQ(rows[i]["spp"], 2);
    EXPECT_EQ(rows[i]["est_relmse"], rep["jobs"][i]["stats"]["est_relmse"]);
    EXPECT_GT(rows[i]["est_relmse"].get<double>(), 0.0);
    EXPECT_TRUE(rows[i]["relmse"].is_null());  // no reference
    ASSERT_EQ(rows[i]["baseline"], baseline[i]) << rows[i].dump();
    const double t = rows[i]["render_seconds"];
    const double t0 = rows[baseline[i]]["render_seconds"];
    EXPECT_DOUBLE_EQ(rows[i]["speedup"].get<double>(), t0 / t) << i;
    EXPECT_DOUBLE_EQ(rows[i]["efficiency"].get<double>(), (t0 / t) / threads[i]) << i;
  }
  EXPECT_DOUBLE_EQ(rows[0]["speedup"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(rows[1]["speedup"].get<double>(), 1.0);
  const std::string table = rep["summary"]["table"];
  std::printf("%s", table.c_str());
  for (const char* word : {"speed-up", "independent", "cornell-bunny", "32×32", "est_relmse"})
    EXPECT_NE(table.find(word), std::string::npos) << word << "\n" << table;
}

TEST(ServerJobs, ListedBatchAndAFullQueue) {
  server::ServerOptions o = test_options();
  o.max_queue = 2;
  TestServer s(o);
  auto c = s.client();
  const nlohmann::json list = {{"jobs", {render_body(inline_box()), render_body(named("cornell-bunny"))}}};
  auto r = post_json(c, "/v1/batches", list);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const nlohmann::json b = nlohmann::json::parse(r->body);
  for (const auto& j : b["jobs"]) EXPECT_EQ(wait_job(s, j["id"])["state"], "done");
  auto g = c.Get(("/v1/batches/" + b["id"].get<std::string>()).c_str());
  ASSERT_TRUE(g);
  const nlohmann::json rows = nlohmann::json::parse(g->body)["summary"]["rows"];
  EXPECT_EQ(rows[1]["label"]["entry"], 1);
  // Two scenes: nothing to compare, so no speed-up (even with equal configs).
  EXPECT_EQ(rows[0]["scene"], "inline glTF");
  EXPECT_EQ(rows[1]["scene"], "cornell-bunny");
  for (const auto& row : rows) {
    EXPECT_TRUE(row["speedup"].is_null()) << row.dump();
    EXPECT_TRUE(row["efficiency"].is_null()) << row.dump();
    EXPECT_GT(row["render_seconds"].get<double>(), 0.0) << row.dump();
  }

  // Three more than fit: one slow job runs, two wait, the next is refused.
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) {
    auto a = post_json(c, "/v1/jobs", slow_body());
    ASSERT_TRUE(a);
    ASSERT_EQ(a->status, 202) << i << " " << a->body;
    ids.push_back(nlohmann::json::parse(a->body)["id"]);
    if (i == 0) {  // let the dispatcher take the first, so two can queue behind it
      for (int k = 0; k < 2000 && server_metric(s, "tessera_jobs{state=\"running\"}") < 1.0; ++k) std::this_thread::sleep_for(1ms);
    }
  }
  auto full = post_json(c, "/v1/jobs", render_body(inline_box()));
  ASSERT_TRUE(full);
  EXPECT_EQ(full->status, 503);
  EXPECT_EQ(error_code(full), "queue_full");
  EXPECT_EQ(full->get_header_value("Retry-After"), "1");
  auto too_big = post_json(c, "/v1/batches", {{"jobs", {render_body(inline_box()), render_body(inline_box()), render_body(inline_box())}}});
  ASSERT_TRUE(too_big);
  EXPECT_EQ(too_big->status, 422);
  EXPECT_EQ(error_code(too_big), "limit_exceeded");
  for (const std::string& id : ids) c.Delete(("/v1/jobs/" + id).c_str());
  for (const std::string& id : ids) EXPECT_EQ(wait_job(s, id, 10s)["state"], "cancelled");
  expect_still_serves(s);
}

// A job's status names its scene and batch, and splits its life into the
// time it waited and the time it ran: each matches its timestamps, and a job
// queued behind another waited at least until that one finished.
TEST(ServerJobs, StatusCarriesSceneBatchAndQueuedAndRunningSeconds) {
  TestServer s;
  auto c = s.client();
  const std::string blocker = id_of(post_json(c, "/v1/jobs", timed_body(0.5)));
  ASSERT_FALSE(blocker.empty());
  ASSERT_EQ(wait_state(s, blocker, "running")["state"], "running");
  auto b = post_json(c, "/v1/batches",
                     {{"jobs", {render_body(named("cornell-bunny"), tiny_config(16, 1)), render_body(inline_box())}}});
  ASSERT_TRUE(b);
  ASSERT_EQ(b->status, 202) << b->body;
  const nlohmann::json batch = json_of(b);
  const std::string lone = id_of(post_json(c, "/v1/jobs", render_body(named("cornell-bunny"), tiny_config(16, 1))));
  ASSERT_FALSE(lone.empty());

  const nlohmann::json queued = json_of(c.Get(("/v1/jobs/" + lone).c_str()));
  ASSERT_EQ(queued["state"], "queued") << queued.dump();
  EXPECT_EQ(queued["running_seconds"], 0.0);
  EXPECT_TRUE(queued["started_at"].is_null());
  EXPECT_GE(queued["queued_seconds"].get<double>(), 0.0);

  const nlohmann::json first = wait_job(s, blocker);
  ASSERT_EQ(first["state"], "done");
  struct Want {
    std::string id, scene;
    nlohmann::json batch;
  };
  const std::vector<Want> wants = {{batch["jobs"][0]["id"], "cornell-bunny", batch["id"]},
                                   {batch["jobs"][1]["id"], "inline glTF", batch["id"]},
                                   {lone, "cornell-bunny", nullptr}};
  for (const Want& w : wants) {
    const nlohmann::json st = wait_job(s, w.id);
    SCOPED_TRACE(st.dump());
    ASSERT_EQ(st["state"], "done");
    EXPECT_EQ(st["scene"], w.scene);
    EXPECT_EQ(st["batch"], w.batch);
    const double created = st["created_at"], started = st["started_at"], finished = st["finished_at"];
    const double queued_s = st["queued_seconds"], running_s = st["running_seconds"];
    // Durations come from a monotonic clock, timestamps from the wall clock,
    // read a moment apart: the same to well within the 0.3 s or more waited.
    EXPECT_NEAR(queued_s, started - created, 0.05);
    EXPECT_NEAR(running_s, finished - started, 0.05);
    EXPECT_GE(queued_s, first["finished_at"].get<double>() - created - 0.05) << "it could not start before the blocker ended";
    EXPECT_GE(running_s, st["stats"]["render_seconds"].get<double>());
  }
  EXPECT_TRUE(first["batch"].is_null());
}

// A batch whose jobs have all ended, not all done, is "partial".
TEST(ServerJobs, ABatchWithACancelledJobEndsPartial) {
  TestServer s;
  auto c = s.client();
  auto b = post_json(c, "/v1/batches", {{"jobs", {timed_body(0.3), render_body(inline_box())}}});
  ASSERT_TRUE(b);
  ASSERT_EQ(b->status, 202) << b->body;
  const nlohmann::json batch = json_of(b);
  const std::string url = "/v1/batches/" + batch["id"].get<std::string>();
  const std::string running = batch["jobs"][0]["id"], queued = batch["jobs"][1]["id"];
  ASSERT_EQ(wait_state(s, running, "running")["state"], "running");
  EXPECT_EQ(json_of(c.Get(url.c_str()))["state"], "running");
  auto d = c.Delete(("/v1/jobs/" + queued).c_str());
  ASSERT_TRUE(d);
  EXPECT_EQ(d->status, 202);
  EXPECT_EQ(json_of(d)["state"], "cancelled");
  // One job cancelled, one still running: not yet partial.
  EXPECT_EQ(json_of(c.Get(url.c_str()))["state"], "running");
  EXPECT_EQ(wait_job(s, running)["state"], "done");
  const nlohmann::json rep = json_of(c.Get(url.c_str()));
  EXPECT_EQ(rep["state"], "partial") << rep.dump();
  EXPECT_EQ(rep["jobs"][0]["state"], "done");
  EXPECT_EQ(rep["jobs"][1]["state"], "cancelled");
}

// A client waiting on POST /v1/render whose job is cancelled by someone else
// is told so: 409 cancelled, naming the job.
TEST(ServerJobs, AWaitedForRenderThatIsCancelledAnswers409Cancelled) {
  TestServer s;
  auto waiting = std::async(std::launch::async, [&] {
    auto c = s.client();
    return post_json(c, "/v1/render", slow_body());
  });
  auto c = s.client();
  std::string id;
  for (int i = 0; i < 3000 && id.empty(); ++i) {
    const nlohmann::json l = json_of(c.Get("/v1/jobs?state=running"));
    if (l.is_object() && !l["jobs"].empty()) id = l["jobs"][0]["id"];
    else std::this_thread::sleep_for(10ms);
  }
  ASSERT_FALSE(id.empty()) << "the render never ran";
  auto d = c.Delete(("/v1/jobs/" + id).c_str());
  ASSERT_TRUE(d);
  EXPECT_EQ(d->status, 202);
  const httplib::Result r = waiting.get();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409) << r->body;
  EXPECT_EQ(error_code(r), "cancelled");
  EXPECT_EQ(r->get_header_value("X-Tessera-Job"), id);
  expect_still_serves(s);
}

}  // namespace
}  // namespace tessera::test

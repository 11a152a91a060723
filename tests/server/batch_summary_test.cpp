// The batch summary compares like with like: speed-ups only between jobs of
// one scene whose configs differ in threads alone, against the one with the
// fewest threads; every row names its scene, size, spp and error. Jobs here
// are made up (set times), so every number is exact.
#include "server/batch_summary.h"

#include <gtest/gtest.h>

namespace tessera::server {
namespace {

using json = nlohmann::json;

RenderConfig config_of(const json& j) { return RenderConfig::from_json(j); }

/// A finished job of `seconds` on `scene`, its stats as a render writes them.
SummaryJob done_job(const std::string& scene, const RenderConfig& cfg, nlohmann::ordered_json label, double seconds,
                    json est_relmse = 0.01, json relmse = nullptr) {
  const json stats = {{"render_seconds", seconds},
                      {"samples_per_pixel", cfg.samples_per_pixel()},
                      {"est_relmse", est_relmse},
                      {"relmse", relmse},
                      {"config", cfg.to_json()}};
  const json status = {{"id", "j"}, {"state", "done"}, {"scene", scene}, {"stats", stats}};
  return {"j", std::move(label), status, cfg};
}

SummaryJob job_in(const std::string& state, const std::string& scene, const RenderConfig& cfg, nlohmann::ordered_json label) {
  return {"j", std::move(label), {{"id", "j"}, {"state", state}, {"scene", scene}, {"stats", nullptr}}, cfg};
}

nlohmann::ordered_json sweep_label(int threads, const std::string& sampler) {
  nlohmann::ordered_json l;
  l["threads"] = threads;
  l["sampler"] = sampler;
  return l;
}

nlohmann::ordered_json entry(size_t i) { return {{"entry", i}}; }

RenderConfig with(int threads, const std::string& sampler = "halton-owen") {
  return config_of({{"width", 32}, {"height", 24}, {"spp", {2, 1}}, {"threads", threads}, {"sampler", sampler}});
}

TEST(BatchSummary, ThreadsTimesSamplerSweepComparesWithinEachSampler) {
  // Written order, the last key fastest: (1, owen), (1, independent), (2, owen), (2, independent).
  const std::vector<SummaryJob> jobs = {
      done_job("cornell-bunny", with(1), sweep_label(1, "halton-owen"), 4.0),
      done_job("cornell-bunny", with(1, "independent"), sweep_label(1, "independent"), 1.0),
      done_job("cornell-bunny", with(2), sweep_label(2, "halton-owen"), 2.0),
      done_job("cornell-bunny", with(2, "independent"), sweep_label(2, "independent"), 0.8)};
  const json s = batch_summary(jobs);
  const json& rows = s["rows"];
  ASSERT_EQ(rows.size(), 4u);
  const size_t baseline[] = {0, 1, 0, 1};
  const double speedup[] = {1.0, 1.0, 2.0, 1.25};
  const double efficiency[] = {1.0, 1.0, 1.0, 0.625};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(rows[i]["baseline"], baseline[i]) << i;
    EXPECT_EQ(rows[i]["group"], baseline[i]) << i;  // groups numbered by their first job
    EXPECT_DOUBLE_EQ(rows[i]["speedup"].get<double>(), speedup[i]) << i;
    EXPECT_DOUBLE_EQ(rows[i]["efficiency"].get<double>(), efficiency[i]) << i;
  }
  const std::string table = s["table"];
  EXPECT_NE(table.find("sampler"), std::string::npos) << table;
  EXPECT_NE(table.find("independent"), std::string::npos) << table;
}

TEST(BatchSummary, TheBaselineIsTheFewestThreadsWhereverItIsWritten) {
  const std::vector<SummaryJob> jobs = {done_job("box", with(4), sweep_label(4, "halton-owen"), 1.0),
                                        done_job("box", with(1), sweep_label(1, "halton-owen"), 3.0),
                                        done_job("box", with(2), sweep_label(2, "halton-owen"), 2.0)};
  const json rows = batch_summary(jobs)["rows"];
  for (const json& r : rows) EXPECT_EQ(r["baseline"], 1) << r.dump();
  EXPECT_DOUBLE_EQ(rows[0]["speedup"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(rows[0]["efficiency"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(rows[2]["speedup"].get<double>(), 1.5);
}

TEST(BatchSummary, AListOfTwoScenesHasNoSpeedUp) {
  const std::vector<SummaryJob> jobs = {done_job("inline glTF", with(1), entry(0), 1.0),
                                        done_job("cornell-bunny", with(2), entry(1), 0.5)};
  const json s = batch_summary(jobs);
  for (const json& r : s["rows"]) {
    EXPECT_TRUE(r["speedup"].is_null()) << r.dump();
    EXPECT_TRUE(r["efficiency"].is_null()) << r.dump();
    EXPECT_TRUE(r["group"].is_null()) << r.dump();
  }
  EXPECT_NE(s["table"].get<std::string>().find("–"), std::string::npos);
}

TEST(BatchSummary, AListComparesANamedSceneWithItselfAndNeverTwoInlineScenes) {
  const std::vector<SummaryJob> jobs = {
      done_job("box", with(1), entry(0), 2.0),         done_job("inline GLB", with(1), entry(1), 2.0),
      done_job("box", with(2), entry(2), 1.0),         done_job("inline GLB", with(2), entry(3), 1.0),
      done_job("box", with(2, "sobol-owen"), entry(4), 1.0)};  // another config: no partner
  const json rows = batch_summary(jobs)["rows"];
  EXPECT_DOUBLE_EQ(rows[2]["speedup"].get<double>(), 2.0);
  EXPECT_EQ(rows[2]["baseline"], 0);
  for (size_t i : {1, 3, 4}) EXPECT_TRUE(rows[i]["speedup"].is_null()) << i;
}

TEST(BatchSummary, RowsNameSceneSizeSppAndError) {
  const std::vector<SummaryJob> jobs = {done_job("box", with(1), sweep_label(1, "halton-owen"), 2.0, 0.0125, 0.02),
                                        done_job("box", with(2), sweep_label(2, "halton-owen"), 1.0, nullptr)};
  const json s = batch_summary(jobs);
  const json& r = s["rows"][0];
  EXPECT_EQ(r["scene"], "box");
  EXPECT_EQ(r["width"], 32);
  EXPECT_EQ(r["height"], 24);
  EXPECT_EQ(r["spp"], 2);
  EXPECT_EQ(r["threads"], 1);
  EXPECT_DOUBLE_EQ(r["est_relmse"].get<double>(), 0.0125);
  EXPECT_DOUBLE_EQ(r["relmse"].get<double>(), 0.02);
  EXPECT_TRUE(s["rows"][1]["est_relmse"].is_null());
  EXPECT_TRUE(s["rows"][1]["relmse"].is_null());
  const std::string table = s["table"];
  for (const char* word : {"scene", "size", "spp", "est_relmse", "relmse", "32×24", "0.0125", "0.02"})
    EXPECT_NE(table.find(word), std::string::npos) << word << "\n" << table;
}

TEST(BatchSummary, SpeedUpWaitsForTheBaselineAndPassesOverAFailedOne) {
  std::vector<SummaryJob> jobs = {job_in("running", "box", with(1), sweep_label(1, "halton-owen")),
                                  done_job("box", with(2), sweep_label(2, "halton-owen"), 1.0),
                                  done_job("box", with(4), sweep_label(4, "halton-owen"), 0.5)};
  json rows = batch_summary(jobs)["rows"];
  EXPECT_EQ(rows[1]["baseline"], 0);
  EXPECT_TRUE(rows[1]["speedup"].is_null());  // not against itself while the 1-thread job runs
  EXPECT_TRUE(rows[0]["render_seconds"].is_null());

  jobs[0] = job_in("cancelled", "box", with(1), sweep_label(1, "halton-owen"));
  rows = batch_summary(jobs)["rows"];
  EXPECT_EQ(rows[2]["baseline"], 1);
  EXPECT_DOUBLE_EQ(rows[2]["speedup"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(rows[2]["efficiency"].get<double>(), 1.0);
}

TEST(BatchSummary, AnExpiredJobShowsNulls) {
  const std::vector<SummaryJob> jobs = {done_job("box", with(1), sweep_label(1, "halton-owen"), 1.0),
                                        {"gone", sweep_label(2, "halton-owen"), {{"id", "gone"}, {"state", "expired"}}, std::nullopt}};
  const json rows = batch_summary(jobs)["rows"];
  EXPECT_EQ(rows[1]["state"], "expired");
  EXPECT_TRUE(rows[1]["speedup"].is_null());
  EXPECT_TRUE(rows[1]["scene"].is_null());
  EXPECT_TRUE(rows[0]["group"].is_null());  // alone now
}

TEST(BatchSummary, TableColumnsLineUpWithWideCharacters) {
  const std::vector<SummaryJob> jobs = {done_job("box", with(1), sweep_label(1, "halton-owen"), 1.0),
                                        job_in("queued", "box", with(2), sweep_label(2, "halton-owen"))};
  const std::string table = batch_summary(jobs)["table"];
  // Every line's "state" column starts at the same screen column.
  std::vector<size_t> starts;
  size_t pos = 0;
  while (pos < table.size()) {
    const size_t end = table.find('\n', pos);
    const std::string line = table.substr(pos, end - pos);
    const size_t at = line.find(starts.empty() ? "state" : (starts.size() == 1 ? "done" : "queued"));
    size_t cols = 0;
    for (size_t k = 0; k < at; ++k) cols += (static_cast<unsigned char>(line[k]) & 0xC0) != 0x80;
    starts.push_back(cols);
    pos = end + 1;
  }
  ASSERT_EQ(starts.size(), 3u) << table;
  EXPECT_EQ(starts[0], starts[1]) << table;
  EXPECT_EQ(starts[0], starts[2]) << table;
}

}  // namespace
}  // namespace tessera::server

#include "server/batch_summary.h"

#include "server/scene_source.h"
#include "server/text_table.h"

#include <cstdio>
#include <map>

namespace tessera::server {
namespace {

using json = nlohmann::json;

constexpr const char* kNone = "–";  // a null cell

/// A listed batch labels its jobs {"entry": i}; "entry" is no config key, so
/// a sweep's labels never carry it.
bool is_listed(const std::vector<SummaryJob>& jobs) { return !jobs.empty() && jobs[0].label.contains("entry"); }

/// Which scene a job rendered, as far as the batch can tell: a sweep renders
/// one scene; in a listed batch a named scene is its name, and each inline
/// scene is its own (two inline documents are never compared).
std::string scene_key(const SummaryJob& j, bool listed, size_t index) {
  if (!listed) return "sweep";
  const std::string label = j.status.value("scene", "");
  return SceneLibrary::valid_name(label) ? "name:" + label : "entry:" + std::to_string(index);
}

/// Jobs whose keys are equal differ in `threads` alone.
std::string group_key(const SummaryJob& j, bool listed, size_t index) {
  json cfg = j.config->to_json();
  cfg.erase("threads");
  return scene_key(j, listed, index) + "\n" + cfg.dump();
}

json number_or_null(const json& stats, const char* key) {
  if (!stats.is_object()) return nullptr;
  const auto it = stats.find(key);
  return it != stats.end() && it->is_number() ? *it : json(nullptr);
}

/// What one row shows, before the speed-ups are known.
struct Row {
  std::string state;
  bool live = false;   ///< queued, running or done: it has or will have a time
  bool timed = false;  ///< done with a positive render time: it can be compared
  double seconds = 0.0;
  double spp = 0.0;
  int threads = 0;
  std::optional<size_t> group, baseline;
  json speedup, efficiency;
};

Row row_of(const SummaryJob& j) {
  Row r;
  r.state = j.status.value("state", "expired");
  if (!j.config) return r;
  r.threads = j.config->resolved_threads();
  r.spp = j.config->samples_per_pixel();
  r.live = r.state == "queued" || r.state == "running" || r.state == "done";
  const json& stats = j.status.contains("stats") ? j.status["stats"] : json(nullptr);
  if (r.state == "done" && stats.is_object()) {
    r.seconds = stats.value("render_seconds", 0.0);
    r.spp = stats.value("samples_per_pixel", r.spp);  // progressive renders choose their own
    r.timed = r.seconds > 0.0 && r.spp > 0.0;
  }
  return r;
}

/// Fills group, baseline, speed-up and efficiency for every group of two or
/// more jobs. The baseline is the member with the fewest threads that has or
/// will have a time (a failed or cancelled one is passed over), so a number
/// shown never changes its meaning later. Speed-up is samples per second
/// over the baseline's: t0 / t when both rendered the same spp, and still
/// fair for time-limited renders.
void compare_within_groups(const std::vector<SummaryJob>& jobs, std::vector<Row>& rows) {
  const bool listed = is_listed(jobs);
  std::map<std::string, std::vector<size_t>> groups;
  std::vector<std::string> order;  // groups numbered by their first job
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (!jobs[i].config) continue;
    const std::string key = group_key(jobs[i], listed, i);
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(i);
  }
  size_t number = 0;
  for (const std::string& key : order) {
    const std::vector<size_t>& members = groups[key];
    if (members.size() < 2) continue;
    std::optional<size_t> base;
    for (size_t i : members)
      if (rows[i].live && (!base || rows[i].threads < rows[*base].threads)) base = i;
    for (size_t i : members) {
      Row& r = rows[i];
      r.group = number;
      r.baseline = base;
      if (!base || !r.timed || !rows[*base].timed) continue;
      const Row& b = rows[*base];
      const double speedup = (b.seconds / r.seconds) * (r.spp / b.spp);
      r.speedup = speedup;
      r.efficiency = speedup / (double(r.threads) / double(b.threads));
    }
    ++number;
  }
}

std::string format(const char* fmt, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string cell(const json& v, const char* fmt) { return v.is_number() ? format(fmt, v.get<double>()) : kNone; }

/// The label keys the table shows beside its fixed columns (which already
/// show the entry index, size, spp and threads).
std::vector<std::string> label_columns(const std::vector<SummaryJob>& jobs) {
  std::vector<std::string> keys;
  if (jobs.empty()) return keys;
  for (const auto& [k, v] : jobs[0].label.items()) {
    (void)v;
    if (k != "entry" && k != "threads" && k != "width" && k != "height" && k != "spp") keys.push_back(k);
  }
  return keys;
}

}  // namespace

nlohmann::json batch_summary(const std::vector<SummaryJob>& jobs) {
  std::vector<Row> facts;
  for (const SummaryJob& j : jobs) facts.push_back(row_of(j));
  compare_within_groups(jobs, facts);

  const std::vector<std::string> extra = label_columns(jobs);
  std::vector<std::vector<std::string>> table;
  std::vector<std::string> head = {"#", "scene", "size", "spp", "threads"};
  head.insert(head.end(), extra.begin(), extra.end());
  for (const char* h : {"state", "seconds", "vs #", "speed-up", "efficiency", "est_relmse", "relmse"}) head.push_back(h);
  table.push_back(head);

  json rows = json::array();
  for (size_t i = 0; i < jobs.size(); ++i) {
    const SummaryJob& j = jobs[i];
    const Row& r = facts[i];
    const json& stats = j.status.contains("stats") ? j.status["stats"] : json(nullptr);
    const bool known = j.config.has_value();
    const json scene = j.status.contains("scene") ? j.status["scene"] : json(nullptr);
    const auto opt = [](const std::optional<size_t>& v) { return v ? json(*v) : json(nullptr); };
    json row = {{"index", i},
                {"id", j.id},
                {"label", json(j.label)},
                {"scene", scene},
                {"width", known ? json(j.config->width) : json(nullptr)},
                {"height", known ? json(j.config->height) : json(nullptr)},
                {"spp", known ? json(r.spp) : json(nullptr)},
                {"threads", known ? json(r.threads) : json(nullptr)},
                {"state", r.state},
                {"render_seconds", r.timed ? json(r.seconds) : json(nullptr)},
                {"build_seconds", number_or_null(stats, "build_seconds")},
                {"accel_cached", stats.is_object() && stats.contains("accel_cached") ? stats["accel_cached"] : json(nullptr)},
                {"group", opt(r.group)},
                {"baseline", opt(r.baseline)},
                {"speedup", r.speedup},
                {"efficiency", r.efficiency},
                {"est_relmse", number_or_null(stats, "est_relmse")},
                {"relmse", number_or_null(stats, "relmse")}};

    std::vector<std::string> cells = {std::to_string(i), scene.is_string() ? scene.get<std::string>() : kNone,
                                      known ? std::to_string(j.config->width) + "×" + std::to_string(j.config->height) : kNone,
                                      known ? format("%.0f", r.spp) : kNone, known ? std::to_string(r.threads) : kNone};
    for (const std::string& k : extra) {
      const auto v = j.label.find(k);
      cells.push_back(v == j.label.end() ? kNone : v->is_string() ? v->get<std::string>() : v->dump());
    }
    cells.insert(cells.end(), {r.state, cell(row["render_seconds"], "%.4f"), r.baseline ? std::to_string(*r.baseline) : kNone,
                               cell(r.speedup, "%.2f"), cell(r.efficiency, "%.2f"), cell(row["est_relmse"], "%.3g"),
                               cell(row["relmse"], "%.3g")});
    rows.push_back(std::move(row));
    table.push_back(std::move(cells));
  }
  return {{"baseline",
           "per group of jobs on one scene whose configs differ in threads alone: its job with the fewest threads, "
           "passing over failed and cancelled ones"},
          {"rows", rows},
          {"table", text_table(table)}};
}

}  // namespace tessera::server

#include "server/batch.h"

#include "server/api_error.h"

#include <cstdio>

namespace tessera::server {
namespace {

std::string at(const std::string& field, size_t i) { return field + "[" + std::to_string(i) + "]"; }

[[noreturn]] void too_many(const std::string& field, size_t n, const ServerOptions& opt) {
  throw ApiError(422, "limit_exceeded",
                 field + ": " + std::to_string(n) + " jobs exceed this server's limit of " + std::to_string(opt.max_queue) +
                     " per batch (--max-queue)",
                 field);
}

std::vector<BatchEntry> parse_list(const Json& jobs, SceneLibrary& scenes, const ServerOptions& opt) {
  if (!jobs.is_array() || jobs.empty()) throw ApiError(422, "invalid", "jobs: expected a non-empty array of {scene, config}", "jobs");
  if (jobs.size() > size_t(opt.max_queue)) too_many("jobs", jobs.size(), opt);
  std::vector<BatchEntry> out;
  for (size_t i = 0; i < jobs.size(); ++i) out.push_back({parse_render_request(jobs[i], scenes, opt, at("jobs", i)), {{"entry", i}}});
  return out;
}

std::vector<BatchEntry> parse_sweep(const Json& body, SceneLibrary& scenes, const ServerOptions& opt) {
  const Json& sweep = body["sweep"];
  if (!sweep.is_object() || sweep.empty())
    throw ApiError(422, "invalid", "sweep: expected an object of config keys to lists of values", "sweep");
  size_t count = 1;
  std::vector<std::pair<std::string, const Json*>> axes;
  for (const auto& [key, values] : sweep.items()) {
    const std::string f = "sweep." + key;
    if (key == "scene_index") throw ApiError(422, "invalid", f + ": the scene cannot be swept (list the jobs instead)", f);
    if (!values.is_array() || values.empty()) throw ApiError(422, "invalid", f + ": expected a non-empty array of values", f);
    count *= values.size();
    if (count > size_t(opt.max_queue)) too_many("sweep", count, opt);
    axes.emplace_back(key, &values);
  }
  const RenderConfig base = body.contains("config") ? parse_config(body["config"]) : RenderConfig();
  // Every combination is validated before the scene is loaded.
  std::vector<std::pair<RenderConfig, Json>> configs;
  for (size_t n = 0; n < count; ++n) {
    RenderConfig cfg = base;
    Json label = Json::object();
    size_t rest = n;
    std::vector<size_t> index(axes.size());
    for (size_t a = axes.size(); a-- > 0;) {  // the last axis varies fastest
      index[a] = rest % axes[a].second->size();
      rest /= axes[a].second->size();
    }
    for (size_t a = 0; a < axes.size(); ++a) {
      const auto& [key, values] = axes[a];
      const Json& v = (*values)[index[a]];
      const std::string f = at("sweep." + key, index[a]);
      try {
        cfg.set(key, nlohmann::json(v));
      } catch (const InputError& e) {
        throw ApiError(422, "invalid", f + ": " + std::string(e.what()), f);
      }
      label[key] = v;
    }
    check_limits(cfg, opt, at("sweep", n));
    configs.emplace_back(cfg, label);
  }
  Json one = {{"scene", body["scene"]}};
  if (body.contains("config")) one["config"] = body["config"];
  const RenderRequest first = parse_render_request(one, scenes, opt);
  std::vector<BatchEntry> out;
  for (auto& [cfg, label] : configs) {
    RenderRequest r = first;  // the scene (and an unchanged reference) is shared, not copied
    // A sweep over width, height or reference needs the reference that fits each entry.
    if (cfg.reference != first.config.reference || cfg.width != first.config.width || cfg.height != first.config.height)
      r.reference = load_request_reference(cfg, r.scene, at("sweep", out.size()));
    if (cfg.environment != first.config.environment)
      r.environment_map = load_request_environment(cfg, r.scene, at("sweep", out.size()));
    r.config = cfg;
    out.push_back({std::move(r), std::move(label)});
  }
  return out;
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// Columns padded to their widest cell, for people reading the JSON.
std::string text_table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> width;
  for (const auto& r : rows)
    for (size_t c = 0; c < r.size(); ++c) {
      if (width.size() <= c) width.push_back(0);
      width[c] = std::max(width[c], r[c].size());
    }
  std::string out;
  for (const auto& r : rows) {
    std::string line;
    for (size_t c = 0; c < r.size(); ++c) {
      line += r[c];
      if (c + 1 < r.size()) line += std::string(width[c] - r[c].size() + 2, ' ');
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace

std::vector<BatchEntry> parse_batch(const Json& body, SceneLibrary& scenes, const ServerOptions& opt) {
  if (!body.is_object()) throw ApiError(422, "invalid", "body: expected a JSON object, got " + type_name(body), {});
  const bool list = body.contains("jobs");
  for (const auto& [k, v] : body.items()) {
    (void)v;
    const bool ok = k == "priority" || k == "max_attempts" || (list ? k == "jobs" : (k == "scene" || k == "config" || k == "sweep"));
    if (!ok)
      throw ApiError(422, "invalid",
                     k + ": unknown key (a batch is {\"jobs\": [...]} or {\"scene\", \"config\", \"sweep\"}, with"
                         " optional \"priority\" and \"max_attempts\" for all its jobs)",
                     k);
  }
  // The batch's priority and max_attempts hold for every job that names none of its own.
  JobOptions all;
  parse_job_options(body, all);
  if (!list && !body.contains("scene")) throw ApiError(422, "invalid", "scene: required (or give \"jobs\")", "scene");
  if (!list && !body.contains("sweep")) throw ApiError(422, "invalid", "sweep: required with \"scene\" (or give \"jobs\")", "sweep");
  std::vector<BatchEntry> entries = list ? parse_list(body["jobs"], scenes, opt) : parse_sweep(body, scenes, opt);
  for (size_t i = 0; i < entries.size(); ++i) {
    const Json* own = list ? &body["jobs"][i] : nullptr;
    if (!own || !own->contains("priority")) entries[i].request.options.priority = all.priority;
    if (!own || !own->contains("max_attempts")) entries[i].request.options.max_attempts = all.max_attempts;
  }
  return entries;
}

nlohmann::json batch_report(const Batch& batch, const JobStore& store) {
  using nlohmann::json;
  json jobs = json::array(), rows = json::array();
  std::vector<std::vector<std::string>> table;
  std::vector<std::string> head = {"#"};
  if (!batch.labels.empty())
    for (const auto& [k, v] : batch.labels[0].items()) {
      (void)v;
      head.push_back(k);
    }
  for (const char* h : {"state", "seconds", "speed-up", "efficiency"}) head.push_back(h);
  table.push_back(head);

  double t0 = 0.0;
  int threads0 = 0;
  size_t queued = 0, running = 0, done = 0, other = 0;
  for (size_t i = 0; i < batch.job_ids.size(); ++i) {
    const std::shared_ptr<Job> job = store.job(batch.job_ids[i]);
    json row = {{"index", i}, {"id", batch.job_ids[i]}, {"label", json(batch.labels[i])}};
    std::vector<std::string> cells = {std::to_string(i)};
    for (const auto& [k, v] : batch.labels[i].items()) {
      (void)k;
      cells.push_back(v.is_string() ? v.get<std::string>() : v.dump());
    }
    if (!job) {
      jobs.push_back({{"id", batch.job_ids[i]}, {"state", "expired"}});
      row.update({{"state", "expired"}, {"render_seconds", nullptr}, {"speedup", nullptr}, {"efficiency", nullptr}});
      for (const char* c : {"expired", "-", "-", "-"}) cells.push_back(c);
      ++other;
    } else {
      const JobState s = job->state();
      queued += s == JobState::Queued;
      running += s == JobState::Running;
      done += s == JobState::Done;
      other += s == JobState::Failed || s == JobState::Cancelled;
      jobs.push_back(job->status_json());
      const double t = s == JobState::Done ? job->render_seconds() : 0.0;
      const int threads = job->config().resolved_threads();
      if (i == 0 && s == JobState::Done) {
        t0 = t;
        threads0 = threads;
      }
      row["state"] = state_name(s);
      cells.push_back(state_name(s));
      if (s == JobState::Done && t0 > 0.0 && t > 0.0) {
        const double speedup = t0 / t;
        const double efficiency = speedup / (double(threads) / double(threads0));
        row.update({{"render_seconds", t}, {"speedup", speedup}, {"efficiency", efficiency}});
        cells.insert(cells.end(), {fixed(t, 4), fixed(speedup, 2), fixed(efficiency, 2)});
      } else {
        row.update({{"render_seconds", s == JobState::Done ? json(t) : json(nullptr)}, {"speedup", nullptr}, {"efficiency", nullptr}});
        cells.insert(cells.end(), {s == JobState::Done ? fixed(t, 4) : "-", "-", "-"});
      }
    }
    rows.push_back(row);
    table.push_back(cells);
  }
  const size_t n = batch.job_ids.size();
  const char* state = done == n ? "done" : (queued + running == 0 ? "partial" : (queued == n ? "queued" : "running"));
  return {{"id", batch.id},
          {"state", state},
          {"jobs", jobs},
          {"summary", {{"baseline", "entry 0"}, {"rows", rows}, {"table", text_table(table)}}}};
}

}  // namespace tessera::server

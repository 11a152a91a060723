#include "server/batch.h"

#include "server/api_error.h"
#include "server/batch_summary.h"
#include "server/memory_budget.h"

namespace tessera::server {
namespace {

std::string at(const std::string& field, size_t i) { return field + "[" + std::to_string(i) + "]"; }

[[noreturn]] void too_many(const std::string& field, size_t n, const ServerOptions& opt) {
  throw ApiError(422, "limit_exceeded",
                 field + ": " + std::to_string(n) + " jobs exceed this server's limit of " + std::to_string(opt.max_queue) +
                     " per batch (--max-queue)",
                 field);
}

std::vector<BatchEntry> parse_list(const Json& jobs, SceneLibrary& scenes, PreparedSceneCache& prepared,
                                   const ServerOptions& opt) {
  if (!jobs.is_array() || jobs.empty()) throw ApiError(422, "invalid", "jobs: expected a non-empty array of {scene, config}", "jobs");
  if (jobs.size() > size_t(opt.max_queue)) too_many("jobs", jobs.size(), opt);
  std::vector<BatchEntry> out;
  for (size_t i = 0; i < jobs.size(); ++i) out.push_back({check_render_request(jobs[i], scenes, prepared, opt, at("jobs", i)), {{"entry", i}}});
  return out;
}

std::vector<BatchEntry> parse_sweep(const Json& body, SceneLibrary& scenes, PreparedSceneCache& prepared,
                                    const ServerOptions& opt) {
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
  const CheckedRequest first = check_render_request(one, scenes, prepared, opt);
  std::vector<BatchEntry> out;
  for (auto& [cfg, label] : configs) {
    const std::string f = at("sweep", out.size());
    CheckedRequest r = first;  // the scene spec is shared, not copied
    // An entry's own film, reference or environment is checked for it.
    if (cfg.width != first.config.width || cfg.height != first.config.height) {
      const uint64_t allowance = scene_allowance(cfg, opt, f);
      const SceneCheck sc = scenes.check(*first.scene_spec, cfg.scene_index, allowance);
      r.estimated_bytes = sc.bytes + (memory_shares(opt).per_request - allowance);
    }
    if (cfg.reference != first.config.reference || cfg.width != first.config.width || cfg.height != first.config.height ||
        cfg.environment != first.config.environment) {
      const SceneCheck sc = scenes.check(*first.scene_spec, cfg.scene_index);
      const LoadedScene where{nullptr, sc.label, 0.0, sc.folder};
      (void)load_request_reference(cfg, where, f);
      (void)load_request_environment(cfg, where, prepared, f);
    }
    r.config = cfg;
    out.push_back({std::move(r), std::move(label)});
  }
  return out;
}

}  // namespace

std::vector<BatchEntry> parse_batch(const Json& body, SceneLibrary& scenes, PreparedSceneCache& prepared,
                                    const ServerOptions& opt) {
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
  std::vector<BatchEntry> entries = list ? parse_list(body["jobs"], scenes, prepared, opt) : parse_sweep(body, scenes, prepared, opt);
  for (size_t i = 0; i < entries.size(); ++i) {
    const Json* own = list ? &body["jobs"][i] : nullptr;
    if (!own || !own->contains("priority")) entries[i].request.options.priority = all.priority;
    if (!own || !own->contains("max_attempts")) entries[i].request.options.max_attempts = all.max_attempts;
  }
  return entries;
}

nlohmann::json batch_report(const Batch& batch, const JobStore& store) {
  using nlohmann::json;
  json jobs = json::array();
  std::vector<SummaryJob> summary;
  size_t queued = 0, running = 0, done = 0;
  for (size_t i = 0; i < batch.job_ids.size(); ++i) {
    const std::shared_ptr<Job> job = store.job(batch.job_ids[i]);
    SummaryJob s{batch.job_ids[i], batch.labels[i], {{"id", batch.job_ids[i]}, {"state", "expired"}}, std::nullopt};
    if (job) {
      s.status = job->status_json();
      s.config = job->config();
    }
    // Counted from the status itself, so the state agrees with the rows.
    const std::string st = s.status["state"];
    queued += st == "queued";
    running += st == "running";
    done += st == "done";
    jobs.push_back(s.status);
    summary.push_back(std::move(s));
  }
  const size_t n = batch.job_ids.size();
  const char* state = done == n ? "done" : (queued + running == 0 ? "partial" : (queued == n ? "queued" : "running"));
  return {{"id", batch.id}, {"state", state}, {"jobs", jobs}, {"summary", batch_summary(summary)}};
}

}  // namespace tessera::server

#include "server/render_request.h"

#include "server/api_error.h"
#include "io/environment_image.h"
#include "io/reference_image.h"
#include "render/config_reference.h"
#include "server/base64.h"
#include "server/content_hash.h"
#include "server/memory_budget.h"

#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>

namespace tessera::server {
namespace {

std::string join(const std::string& prefix, const std::string& key) { return prefix.empty() ? key : prefix + "." + key; }

[[noreturn]] void over(const std::string& field, const std::string& what, uint64_t value, uint64_t limit, const char* flag) {
  throw ApiError(422, "limit_exceeded",
                 field + ": " + what + " = " + std::to_string(value) + " exceeds this server's limit of " +
                     std::to_string(limit) + " (" + flag + ")",
                 field);
}

}  // namespace

int ServerOptions::resolved_max_threads() const {
  return max_threads > 0 ? max_threads : std::max(1, int(std::thread::hardware_concurrency()));
}

RenderConfig parse_config(const Json& config, const std::string& field) {
  try {
    return RenderConfig::from_json(nlohmann::json(config));
  } catch (const InputError& e) {
    // RenderConfig names fields "config.<key>"; re-root them where the config sits.
    std::string f = e.field();
    if (field != "config" && f.rfind("config", 0) == 0) f = field + f.substr(6);
    std::string msg = e.what();
    if (field != "config" && msg.rfind("config", 0) == 0) msg = field + msg.substr(6);
    throw ApiError(422, "invalid", msg, f);
  }
}

void check_limits(const RenderConfig& cfg, const ServerOptions& opt, const std::string& field) {
  const uint64_t pixels = uint64_t(cfg.width) * uint64_t(cfg.height);
  if (pixels > opt.max_pixels) over(field + ".width", "width x height", pixels, opt.max_pixels, "--max-pixels");
  const uint64_t samples = pixels * uint64_t(cfg.samples_per_pixel());
  if (samples > opt.max_samples) over(field + ".spp", "width x height x spp", samples, opt.max_samples, "--max-samples");
  const int max_threads = opt.resolved_max_threads();
  if (cfg.resolved_threads() > max_threads)
    over(field + ".threads", "threads", uint64_t(cfg.resolved_threads()), uint64_t(max_threads), "--max-threads");
  if (cfg.max_depth > opt.max_depth) over(field + ".max_depth", "max_depth", uint64_t(cfg.max_depth), uint64_t(opt.max_depth), "--max-depth");
}

std::shared_ptr<const RgbImage> load_request_reference(const RenderConfig& cfg, const LoadedScene& scene,
                                                       const std::string& field) {
  if (cfg.reference.empty()) return nullptr;
  const std::string f = field + ".reference";
  if (scene.folder.empty())
    throw ApiError(403, "forbidden",
                   f + ": an inline scene has no folder to read '" + cfg.reference +
                       "' from (name a scene of the server's --scenes folder)",
                   f);
  try {
    return std::make_shared<const RgbImage>(*load_config_reference(cfg, scene.folder));
  } catch (const InputError& e) {
    // Core names the field "config.reference"; re-root it where this config sits.
    std::string msg = e.what();
    if (msg.rfind("config.reference", 0) == 0) msg = f + msg.substr(16);
    ApiError a = to_api_error(e);
    throw ApiError(a.status(), a.code(), msg, f);
  }
}

PreparedSceneCache::EnvironmentLookup load_request_environment(const RenderConfig& cfg, const LoadedScene& scene,
                                                              PreparedSceneCache& prepared, const std::string& field) {
  if (cfg.environment.kind != EnvironmentSpec::Kind::Image) return {};
  const std::string f = field + ".environment.image";
  const std::string& name = cfg.environment.image;
  // The spec's strength and rotation are baked into the light: part of its key.
  char spec_key[64];
  std::snprintf(spec_key, sizeof spec_key, " strength %a rotation %a", double(cfg.environment.strength),
                double(cfg.environment.rotation_deg));
  try {
    if (name.rfind("data:", 0) == 0) {
      const size_t comma = name.find(',');
      if (comma == std::string::npos || comma < 12 || name.compare(comma - 7, 7, ";base64") != 0)
        throw ApiError(422, "invalid", f + ": expected a data URI of the form data:<type>;base64,<bytes>", f);
      return prepared.get_environment("data " + sha256_hex(name) + spec_key, [&] {
        const std::optional<std::vector<uint8_t>> bytes = base64_decode(std::string_view(name).substr(comma + 1));
        if (!bytes) throw ApiError(422, "invalid", f + ": the data URI's payload is not valid base64", f);
        return std::make_shared<const PreparedEnvironment>(cfg.environment, decode_environment_image(*bytes, f));
      });
    }
    if (scene.folder.empty())
      throw ApiError(403, "forbidden",
                     f + ": an inline scene has no folder to read '" + name +
                         "' from (give the map as a data: URI, or name a scene of the server's --scenes folder)",
                     f);
    const std::filesystem::path p = resolve_inside_folder(scene.folder, name, f);
    std::error_code ec;
    const auto size = std::filesystem::file_size(p, ec);
    const auto mtime = std::filesystem::last_write_time(p, ec);
    if (ec)  // missing or unreadable: the reader names what is wrong
      return {std::make_shared<const PreparedEnvironment>(cfg.environment, read_environment_image(p.string(), f, {}, name)), false};
    const std::string key = "file " + p.string() + " size " + std::to_string(size) + " mtime " +
                            std::to_string(mtime.time_since_epoch().count()) + spec_key;
    return prepared.get_environment(key, [&] {
      return std::make_shared<const PreparedEnvironment>(cfg.environment, read_environment_image(p.string(), f, {}, name));
    });
  } catch (const InputError& e) {
    throw to_api_error(e);
  }
}

void parse_job_options(const Json& body, JobOptions& options, const std::string& field) {
  auto integer = [&](const char* key, int lo, int hi, int& out) {
    if (!body.contains(key)) return;
    const Json& v = body[key];
    const std::string f = join(field, key);
    if (!v.is_number_integer() || v.get<int64_t>() < lo || v.get<int64_t>() > hi)
      throw ApiError(422, "invalid", f + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v.dump(), f);
    out = int(v.get<int64_t>());
  };
  integer("priority", JobOptions::kMinPriority, JobOptions::kMaxPriority, options.priority);
  integer("max_attempts", 1, JobOptions::kMaxAttempts, options.max_attempts);
}

Json stored_request(const CheckedRequest& r) {
  Json j = Json::object();
  j["scene"] = *r.scene_spec;
  j["config"] = Json::parse(r.config.to_json().dump());
  return j;
}

uint64_t scene_allowance(const RenderConfig& cfg, const ServerOptions& opt, const std::string& field) {
  const uint64_t limit = memory_shares(opt).per_request;
  const uint64_t film = uint64_t(cfg.width) * uint64_t(cfg.height) * kFilmBytesPerPixel;
  if (film > limit)
    throw ApiError(422, "over_budget",
                   field + ".width: a " + std::to_string(cfg.width) + "x" + std::to_string(cfg.height) + " film needs " +
                       std::to_string(film) + " bytes, over the " + std::to_string(limit) +
                       " bytes a request may use (half of --max-memory)",
                   field + ".width");
  return limit - film;
}

namespace {

/// The body's keys, job options, config and limits: the cheap part, first,
/// so a request over the limits costs no scene load.
RenderConfig parse_head(const Json& body, const ServerOptions& opt, const std::string& field, JobOptions& options) {
  const std::string where = field.empty() ? "body" : field;
  if (!body.is_object()) throw ApiError(422, "invalid", where + ": expected a JSON object {\"scene\", \"config\"}, got " + type_name(body), field);
  for (const auto& [k, v] : body.items()) {
    (void)v;
    if (k != "scene" && k != "config" && k != "priority" && k != "max_attempts")
      throw ApiError(422, "invalid", join(field, k) + ": unknown key (allowed: scene, config, priority, max_attempts)",
                     join(field, k));
  }
  if (!body.contains("scene")) throw ApiError(422, "invalid", join(field, "scene") + ": required", join(field, "scene"));
  parse_job_options(body, options, field);
  const std::string cfield = join(field, "config");
  RenderConfig cfg = body.contains("config") ? parse_config(body["config"], cfield) : RenderConfig();
  check_limits(cfg, opt, cfield);
  return cfg;
}

/// Runs `f`, an error of the scene re-rooted under `field` (a batch entry).
template <typename F>
auto scene_call(const std::string& field, F&& f) {
  try {
    return f();
  } catch (const ApiError& e) {
    if (field.empty()) throw;
    throw ApiError(e.status(), e.code(), field + "." + e.what(), e.field().empty() ? field : field + "." + e.field());
  }
}

}  // namespace

RenderRequest parse_render_request(const Json& body, SceneLibrary& scenes, PreparedSceneCache& prepared,
                                   const ServerOptions& opt, const std::string& field) {
  RenderRequest r;
  r.config = parse_head(body, opt, field, r.options);
  const std::string cfield = join(field, "config");
  const uint64_t allowance = scene_allowance(r.config, opt, cfield);
  r.scene = scene_call(field, [&] { return scenes.load(body["scene"], r.config.scene_index, allowance); });
  r.scene_spec = body["scene"];
  r.reference = load_request_reference(r.config, r.scene, cfield);
  const PreparedSceneCache::EnvironmentLookup env = load_request_environment(r.config, r.scene, prepared, cfield);
  r.environment = env.prepared;
  r.environment_reused = env.hit;
  return r;
}

CheckedRequest check_render_request(const Json& body, SceneLibrary& scenes, PreparedSceneCache& prepared,
                                    const ServerOptions& opt, const std::string& field) {
  CheckedRequest r;
  r.config = parse_head(body, opt, field, r.options);
  const std::string cfield = join(field, "config");
  const uint64_t allowance = scene_allowance(r.config, opt, cfield);
  const SceneCheck sc = scene_call(field, [&] { return scenes.check(body["scene"], r.config.scene_index, allowance); });
  r.scene_label = sc.label;
  r.estimated_bytes = sc.bytes + (memory_shares(opt).per_request - allowance);
  // The reference is read to check it, and dropped: the job reads it again
  // when it runs. The environment's light stays in the cache for the job.
  const LoadedScene where{nullptr, sc.label, 0.0, sc.folder};
  (void)load_request_reference(r.config, where, cfield);
  (void)load_request_environment(r.config, where, prepared, cfield);
  r.scene_spec = std::make_shared<const Json>(body["scene"]);
  return r;
}

}  // namespace tessera::server

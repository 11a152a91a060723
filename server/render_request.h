#pragma once
/// A render request body {"scene": SCENE, "config": CONFIG}: checked when it
/// arrives (config, limits, the scene's structure and estimated cost against
/// the per-request share of --max-memory; server/memory_budget.h), and loaded
/// into a scene and a validated config when it renders. A queued job holds
/// the checked request (its bytes), not the loaded scene.
#include "core/image.h"
#include "server/json_body.h"
#include "render/render_config.h"
#include "scheduler/prepared_scene.h"
#include "server/scene_source.h"
#include "server/server_options.h"

namespace tessera::server {

/// A job's place in the queue, beside its scene and config in a job body:
/// "priority" (-100…100, higher first) and "max_attempts" (1…10: renders
/// started before a failure that is not the input's is final).
struct JobOptions {
  static constexpr int kMinPriority = -100, kMaxPriority = 100, kMaxAttempts = 10;
  int priority = 0;
  int max_attempts = 2;
};

struct RenderRequest {
  LoadedScene scene;
  /// The SCENE object as sent: what the job database stores (once per
  /// content) to load it again after a restart.
  Json scene_spec;
  RenderConfig config;
  JobOptions options;
  /// Config `reference`, read from the scene's folder at request time (so a
  /// missing or mis-sized file is a 4xx, not a failed job); null = none.
  std::shared_ptr<const RgbImage> reference;
  /// The light of an image environment (config.environment.image), from
  /// the prepared-scene cache or decoded and built at request time; null =
  /// none. `environment_reused`: found in the cache.
  std::shared_ptr<const PreparedEnvironment> environment;
  bool environment_reused = false;
};

/// A request checked and not loaded: what a queued job holds until it runs.
struct CheckedRequest {
  /// The SCENE object as sent, shared by the jobs of a sweep.
  std::shared_ptr<const Json> scene_spec;
  RenderConfig config;
  JobOptions options;
  std::string scene_label;
  uint64_t estimated_bytes = 0;  ///< the scene as loaded plus the film
};

/// CONFIG through RenderConfig's strict parser; ApiError 422 naming config.<key>.
[[nodiscard]] RenderConfig parse_config(const Json& config, const std::string& field = "config");

/// The server's limits: pixels, samples (spp × pixels), threads, depth; 422
/// "limit_exceeded" naming the field and the serve flag that sets the limit.
void check_limits(const RenderConfig& cfg, const ServerOptions& opt, const std::string& field = "config");

/// The reference `cfg` names, read from inside the scene's folder; null when
/// it names none. 403 for an inline scene (it has no folder), 403/404/422
/// naming `<field>.reference` for a path out of the folder, a missing file or
/// a size that differs from the render's.
[[nodiscard]] std::shared_ptr<const RgbImage> load_request_reference(const RenderConfig& cfg, const LoadedScene& scene,
                                                                     const std::string& field = "config");

/// The light of an image environment, its map a data: URI (base64 EXR or
/// Radiance HDR) or a file inside the scene's folder (403 for an inline
/// scene or a path out of the folder; 404/422 naming
/// `<field>.environment.image` for a missing or bad file). Found in
/// `prepared` by the map's identity (a file's path, size and modification
/// time; a data URI's SHA-256) with the spec's strength and rotation, or
/// decoded, built and kept there. Null when the environment is no image.
[[nodiscard]] PreparedSceneCache::EnvironmentLookup load_request_environment(const RenderConfig& cfg,
                                                                            const LoadedScene& scene,
                                                                            PreparedSceneCache& prepared,
                                                                            const std::string& field = "config");

/// Reads "priority" and "max_attempts" of `body` (those present) into
/// `options`; 422 naming `<field>.priority` out of range or not an integer.
void parse_job_options(const Json& body, JobOptions& options, const std::string& field = {});

/// {"scene", "config"} as the job database stores a request: the SCENE as
/// sent, the config as parsed (every key), so it loads the same again.
[[nodiscard]] Json stored_request(const CheckedRequest& r);

/// The bytes a request's film may take and, the rest of the per-request
/// share of --max-memory, those its scene may; 422 over_budget naming
/// `<field>.width` when the film alone is over.
[[nodiscard]] uint64_t scene_allowance(const RenderConfig& cfg, const ServerOptions& opt, const std::string& field = "config");

/// A whole {"scene", "config", "priority"?, "max_attempts"?} object (a POST /v1/render body,
/// or a queued job's when it runs), loaded; `field` prefixes error fields ("jobs[2]").
[[nodiscard]] RenderRequest parse_render_request(const Json& body, SceneLibrary& scenes, PreparedSceneCache& prepared,
                                                 const ServerOptions& opt, const std::string& field = {});

/// The same object checked, nothing loaded and nothing kept but an image
/// environment's light in `prepared`, for the job to find (a POST /v1/jobs
/// body or a batch entry): every error parse_render_request would throw for
/// the request and its scene, images counted by their headers.
[[nodiscard]] CheckedRequest check_render_request(const Json& body, SceneLibrary& scenes, PreparedSceneCache& prepared,
                                                  const ServerOptions& opt, const std::string& field = {});

}  // namespace tessera::server

#pragma once
/// A render request body {"scene": SCENE, "config": CONFIG} turned into a
/// loaded scene and a validated config, held to the server's limits. All
/// of it runs on the HTTP worker, before anything is queued.
#include "json_body.h"
#include "render_config.h"
#include "scene_source.h"
#include "server_options.h"

namespace tessera::server {

struct RenderRequest {
  LoadedScene scene;
  RenderConfig config;
};

/// CONFIG through RenderConfig's strict parser; ApiError 422 naming config.<key>.
[[nodiscard]] RenderConfig parse_config(const Json& config, const std::string& field = "config");

/// The server's limits: pixels, samples (spp × pixels), threads, depth; 422
/// "limit_exceeded" naming the field and the serve flag that sets the limit.
void check_limits(const RenderConfig& cfg, const ServerOptions& opt, const std::string& field = "config");

/// A whole {"scene", "config"} object (a POST /v1/render or /v1/jobs body,
/// or one entry of a batch); `field` prefixes error fields ("jobs[2]").
[[nodiscard]] RenderRequest parse_render_request(const Json& body, SceneLibrary& scenes, const ServerOptions& opt,
                                                 const std::string& field = {});

}  // namespace tessera::server

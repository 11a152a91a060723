#include "scheduler/render_stats.h"

namespace tessera {

namespace {

nlohmann::json opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

}  // namespace

nlohmann::json RenderStats::to_json() const {
  using nlohmann::json;
  json passes_json = json::array();
  for (const PassRecord& p : passes) {
    json pj{{"spp", p.spp}, {"seconds", p.seconds}, {"est_relmse", opt(p.est_relmse)}, {"active_pixels", p.active}};
    if (p.relmse) pj["relmse"] = *p.relmse;
    passes_json.push_back(pj);
  }
  return json{{"load_seconds", load_seconds},
              {"build_seconds", build_seconds},
              {"accel_cached", accel_cached},
              {"environment_cached", environment_cached ? json(*environment_cached) : json(nullptr)},
              {"render_seconds", render_seconds},
              {"rays", {{"camera", counters.camera_rays},
                        {"bounce", counters.bounce_rays},
                        {"shadow", counters.shadow_rays},
                        {"total", counters.rays()}}},
              {"mrays_per_second", mrays_per_second()},
              {"triangle_tests", counters.triangle_tests},
              {"box_tests", counters.box_tests},
              {"hits", counters.hits},
              {"nonfinite_samples", counters.nonfinite_samples},
              {"accel", accel_type_name(accel.accel)},
              {"accel_isa", accel.isa},
              {"accel_build_seconds", accel.build_seconds},
              {"accel_nodes", {{"total", accel.bvh_nodes}, {"blas_leaves", accel.bvh_leaves}}},
              {"accel_bytes_per_triangle", accel.bytes_per_triangle()},
              {"tlas", accel.tlas_used ? "on" : "off"},
              {"tlas_cost_ns", {{"list", accel.tlas_cost_list_ns}, {"tlas", accel.tlas_cost_tlas_ns}}},
              {"tlas_reason", accel.tlas_reason},
              {"blas_count", accel.blas_count},
              {"bvh_nodes", accel.bvh_nodes},
              {"accel_bytes", accel.memory_bytes},
              {"threads", threads},
              {"threads_used", threads_used},
              {"tiles", tiles},
              {"lights", lights},
              {"triangles", triangles},
              {"instanced_triangles", instanced_triangles},
              {"instances", instances},
              {"samples_per_pixel", samples_per_pixel},
              {"spp_per_pixel", {{"min", spp_min}, {"mean", spp_mean}, {"max", spp_max}}},
              {"tiles_cut", tiles_cut},
              {"time_limit_used", time_limit_s > 0.0 ? json(render_seconds / time_limit_s) : json(nullptr)},
              {"cancelled", cancelled},
              {"thread_busy_seconds", thread_busy_seconds},
              {"thread_tiles", thread_tiles},
              {"features_used", features_used},
              {"features_left_out", features_left_out},
              {"relmse_epsilon", relmse_epsilon},
              {"est_relmse", opt(est_relmse)},
              {"est_efficiency", opt(est_efficiency())},
              {"reference", reference.empty() ? json(nullptr) : json(reference)},
              {"mse", opt(mse)},
              {"relmse", opt(relmse)},
              {"est_relmse_bias", opt(est_relmse_bias)},
              {"flip", opt(flip)},
              {"flip_note", flip_note},
              {"progressive", progressive},
              {"stop_reason", stop_reason_name(stop_reason)},
              {"passes", passes_json},
              {"variant", variant},
              {"render_path", variant},  // the old name of "variant", kept for one release
              {"punctual_lights", punctual_lights},
              {"textures", textures},
              {"texture_bytes", texture_bytes},
              {"warnings", warnings}};
}

}  // namespace tessera

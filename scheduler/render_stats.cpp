#include "render_stats.h"

namespace tessera {

nlohmann::json RenderStats::to_json() const {
  using nlohmann::json;
  return json{{"load_seconds", load_seconds},
              {"build_seconds", build_seconds},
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
              {"tlas", accel.tlas_used ? "on" : "off"},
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
              {"cancelled", cancelled},
              {"thread_busy_seconds", thread_busy_seconds},
              {"thread_tiles", thread_tiles},
              {"features_used", features_used},
              {"features_left_out", features_left_out},
              {"render_path", render_path},
              {"punctual_lights", punctual_lights},
              {"textures", textures},
              {"texture_bytes", texture_bytes},
              {"warnings", warnings}};
}

}  // namespace tessera

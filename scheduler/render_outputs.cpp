#include "scheduler/render_outputs.h"

#include "core/input_error.h"
#include "io/image_output.h"
#include "io/output_files.h"
#include "sampling/sampler.h"
#include "scheduler/stats_document.h"

#include <cstdio>
#include <filesystem>

namespace tessera {

void check_render_outputs(const RenderOutputs& out) {
  (void)image_format_for(out.image, out.image_field);
  check_output_path(out.image, out.image_field);
  if (out.stats.empty()) return;
  check_output_path(out.stats, out.stats_field);
  // Staged under one temporary name, the second would overwrite the first.
  std::error_code ec1, ec2;
  if (std::filesystem::weakly_canonical(std::filesystem::absolute(out.image), ec1) ==
          std::filesystem::weakly_canonical(std::filesystem::absolute(out.stats), ec2) &&
      !ec1 && !ec2)
    throw InputError(InputError::Kind::Invalid, out.stats_field,
                     "'" + out.stats + "' is also the image (" + out.image_field + ")");
}

std::string stats_comment(const RenderStats& st, const RenderConfig& cfg) {
  char buf[512];
  int n = std::snprintf(buf, sizeof buf, "tessera: %dx%d, %llu spp (%s), %.3f s render, %d thread%s", cfg.width,
                        cfg.height, (unsigned long long)st.samples_per_pixel,
                        std::string(sampler_type_name(cfg.sampler)).c_str(), st.render_seconds, st.threads,
                        st.threads == 1 ? "" : "s");
  if (st.est_relmse && n > 0 && size_t(n) < sizeof buf)
    n += std::snprintf(buf + n, sizeof buf - size_t(n), ", est relMSE %.4g", *st.est_relmse);
  if (st.relmse && n > 0 && size_t(n) < sizeof buf)
    n += std::snprintf(buf + n, sizeof buf - size_t(n), ", relMSE %.4g vs %s", *st.relmse, st.reference.c_str());
  return buf;
}

void write_render_outputs(const RenderOutputs& out, const Film& film, const RenderStats& st, const RenderConfig& cfg,
                          const nlohmann::json& extra_stats) {
  const ImageFormat format = image_format_for(out.image, out.image_field);
  ImageOutputOptions opt;
  opt.exr = film_exr_options(st, cfg, extra_stats);
  opt.display = out.display;
  opt.comment = stats_comment(st, cfg);
  StagedOutputs staged;
  const RgbImage image = film.image();
  const std::vector<ChannelPlane> extra = holds_extra_channels(format) ? film.extra_channels() : std::vector<ChannelPlane>{};
  staged.stage(out.image, [&](const std::string& tmp) { write_image(tmp, format, image, opt, extra); });
  if (!out.stats.empty()) {
    staged.stage_text(out.stats, stats_document(st, cfg, extra_stats).dump(2) + "\n");
  }
  staged.commit();
}

}  // namespace tessera

#pragma once
/// The files a render writes — the image (its extension picks EXR, PNG or
/// JPEG) and optionally the stats JSON — checked before the scene is loaded
/// and written all or nothing after the render.
#include "io/tonemap.h"
#include "render/film.h"
#include "render/render_config.h"
#include "scheduler/render_stats.h"

#include <nlohmann/json.hpp>

#include <string>

namespace tessera {

struct RenderOutputs {
  std::string image;  ///< .exr, .png, .jpg or .jpeg
  std::string stats;  ///< the stats JSON; "" = none
  std::string image_field = "-o", stats_field = "--stats";  ///< what errors name
  DisplayTransform display;  ///< PNG / JPEG only
};

/// Before any work: the image's extension names a format, each path can be
/// written (check_output_path), and no two outputs are one file. InputError
/// naming the field otherwise.
void check_render_outputs(const RenderOutputs& out);

/// Writes the image (EXR: alpha and the AOVs as extra channels, the stats
/// document in the header; PNG/JPEG: the colour alone, a one-line summary as
/// the image description) and the stats JSON, each to a
/// temporary, and puts them in place only when all are written. On failure
/// it throws and leaves every target as it was. `extra_stats` (an object, or
/// null): keys added to the stats document, in the EXR header and the JSON
/// alike (a render across MPI ranks adds its per-rank figures).
void write_render_outputs(const RenderOutputs& out, const Film& film, const RenderStats& st, const RenderConfig& cfg,
                          const nlohmann::json& extra_stats = nullptr);

/// The one-line summary a PNG or JPEG carries: size, samples, time, threads,
/// noise estimate and error against a reference when there is one.
[[nodiscard]] std::string stats_comment(const RenderStats& st, const RenderConfig& cfg);

}  // namespace tessera

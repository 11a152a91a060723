/// `tessera render`: one scene, one config, one image (EXR, PNG or JPEG).
#include "scheduler/arena_pool.h"
#include "tools/cli_args.h"
#include "tools/cli_common.h"
#include "tools/config_flags.h"
#include "render/error_metrics.h"
#include "scheduler/flip_metric.h"
#include "io/gltf_loader.h"
#include "io/image_output.h"
#include "io/reference_image.h"
#include "render/config_environment.h"
#include "render/config_reference.h"
#include "scheduler/render_outputs.h"
#include "scheduler/render_scene.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>

namespace tessera::cli {
namespace {

constexpr const char* kRenderHelp = R"(usage: tessera render SCENE.gltf|SCENE.glb -o OUT.exr|OUT.png|OUT.jpg [options]

Renders a glTF 2.0 scene with the path tracer and writes the image in the
format its extension names: a linear-RGB OpenEXR whose header carries the
stats and the effective config, or an 8-bit sRGB PNG or JPEG for viewing
(with a one-line summary of the stats as its description). The outputs are
checked before the scene is loaded and put in place together once all are
written: a failed write leaves the old files as they were.

options:
  -o, --output FILE     the image to write (required): .exr, .png, .jpg or
                        .jpeg; any other extension is refused
  --exposure STOPS      PNG/JPEG: scale the linear values by 2^STOPS first
                        (default 0, within [-64, 64])
  --tonemap NAME        PNG/JPEG: the tone curve before sRGB:
                          clamp  clip to [0, 1] (default)
                          aces   filmic ACES curve (Hill's RRT+ODT fit)
)";

constexpr const char* kRenderHelpTail = R"(  --stats FILE          also write the stats as JSON
  --reference REF.exr   compare against this image (same size): stats mse,
                        relmse and flip (HDR-FLIP, if flip-evaluator is
                        installed: tools/bootstrap.sh flip). The config key
                        `reference` does the same with a file name inside the
                        scene's folder.
  --no-flip             with a reference, skip FLIP (it takes a second or so)

Progressive rendering: --set time_limit_s=S and/or --set target_relmse=E
render passes that double the samples, the last sized to fill S seconds or
to reach relMSE E (the true one with a reference, else the estimate);
max_spp caps them. --set 'adaptive={"threshold":0.02}' stops each pixel once
its relative standard error and its neighbours' are below the threshold
(EXR channel spp: the samples each pixel took). The stats list every pass
(spp, seconds, est_relmse, relmse).
  --quiet               no summary on stdout, no progress bar
  -h, --help            this text
)";

void print_summary(const RenderStats& st, const std::string& out) {
  std::printf("wrote %s\n", out.c_str());
  std::printf("render   %.3f s  (load %.3f s, build %.3f s), %d thread%s, %zu tiles\n", st.render_seconds,
              st.load_seconds, st.build_seconds, st.threads, st.threads == 1 ? "" : "s", st.tiles);
  std::printf("rays     %llu  (camera %llu, bounce %llu, shadow %llu), %.2f Mrays/s\n",
              (unsigned long long)st.counters.rays(), (unsigned long long)st.counters.camera_rays,
              (unsigned long long)st.counters.bounce_rays, (unsigned long long)st.counters.shadow_rays,
              st.mrays_per_second());
  std::printf("tests    %llu triangle, %llu box; hits %llu\n", (unsigned long long)st.counters.triangle_tests,
              (unsigned long long)st.counters.box_tests, (unsigned long long)st.counters.hits);
  std::printf("accel    %s (%s), %zu nodes, %.1f B/triangle, built in %.1f ms; tlas %s (%s)\n",
              std::string(accel_type_name(st.accel.accel)).c_str(), st.accel.isa.c_str(), st.accel.bvh_nodes,
              st.accel.bytes_per_triangle(), st.accel.build_seconds * 1e3, st.accel.tlas_used ? "on" : "off",
              st.accel.tlas_reason.c_str());
  if (st.counters.nonfinite_samples) std::printf("dropped  %llu non-finite samples\n", (unsigned long long)st.counters.nonfinite_samples);
  if (st.progressive || st.passes.size() > 1) {
    std::printf("passes   %zu, %llu spp, stopped by %s:", st.passes.size(), (unsigned long long)st.samples_per_pixel,
                std::string(stop_reason_name(st.stop_reason)).c_str());
    for (const PassRecord& p : st.passes) std::printf(" %llu", (unsigned long long)p.spp);
    std::printf("\n");
    if (st.spp_min != st.spp_max)
      std::printf("spp      per pixel min %llu, mean %.1f, max %llu\n", (unsigned long long)st.spp_min, st.spp_mean,
                  (unsigned long long)st.spp_max);
    if (st.time_limit_s > 0.0)
      std::printf("budget   %.1f%% of time_limit_s %g used\n", 100.0 * st.render_seconds / st.time_limit_s, st.time_limit_s);
  }
  if (st.est_relmse)
    std::printf("noise    est relMSE %.4g (eps %g), est efficiency %.4g /s\n", *st.est_relmse, st.relmse_epsilon,
                st.est_efficiency().value_or(0.0));
  else
    std::printf("noise    est relMSE n/a (needs >= 2 samples per pixel)\n");
  if (st.relmse) {
    std::printf("error    vs %s: relMSE %.4g, MSE %.4g", st.reference.c_str(), *st.relmse, st.mse.value_or(0.0));
    if (st.flip) std::printf(", FLIP %.4f\n", *st.flip);
    else std::printf(" (%s)\n", st.flip_note.c_str());
  }
  for (const std::string& w : st.warnings) std::printf("warning  %s\n", w.c_str());
}

}  // namespace

int run_render(int argc, char** argv) {
  std::string scene_path, reference_path;
  RenderOutputs outputs;
  ConfigFlags config_flags;
  bool quiet = false, flip = true;
  std::string display_option;  // the first of --exposure / --tonemap given
  for (ArgCursor args(argc, argv, "render"); args.next();) {
    const std::string& a = args.arg();
    if (args.help()) {
      std::fputs(kRenderHelp, stdout);
      std::fputs(kConfigFlagsHelp, stdout);
      std::fputs(kRenderHelpTail, stdout);
      return 0;
    } else if (config_flags.take(args)) continue;
    else if (a == "-o" || a == "--output") outputs.image = args.value();
    else if (a == "--exposure") {
      outputs.display.exposure = parse_number(args.value(), a);
      check_exposure(outputs.display.exposure, a);
      if (display_option.empty()) display_option = a;
    } else if (a == "--tonemap") {
      outputs.display.tonemap = tonemap_from_name(args.value(), a);
      if (display_option.empty()) display_option = a;
    }
    else if (a == "--stats") outputs.stats = args.value();
    else if (a == "--reference") reference_path = args.value();
    else if (a == "--no-flip") flip = false;
    else if (a == "--quiet") quiet = true;
    else args.positional(scene_path, " (one scene per render)");
  }
  if (scene_path.empty()) throw UsageError("missing the scene file (see tessera render --help)");
  if (outputs.image.empty()) throw UsageError("missing -o OUT.exr|OUT.png|OUT.jpg (see tessera render --help)");
  check_render_outputs(outputs);
  if (!display_option.empty() && image_format_of(outputs.image) == ImageFormat::Exr)
    throw UsageError(display_option + " applies to .png, .jpg and .jpeg outputs only (an EXR keeps the linear values)");

  const RenderConfig cfg = config_flags.config();
  const auto t0 = std::chrono::steady_clock::now();
  LoadOptions lo;
  lo.scene_index = cfg.scene_index;
  const Scene scene = load_gltf_file(scene_path, lo);
  const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // --reference is the user's own path; the config's key is confined to the scene's folder.
  std::optional<RgbImage> reference;
  std::string reference_name;
  if (!reference_path.empty()) {
    reference = load_reference(reference_path, cfg.width, cfg.height, "--reference");
    reference_name = reference_path;
  } else if (!cfg.reference.empty()) {
    reference = load_config_reference(cfg, std::filesystem::absolute(scene_path).parent_path());
    reference_name = cfg.reference;
  }

  const std::optional<RgbImage> environment_map =
      load_environment_map(cfg, std::filesystem::absolute(scene_path).parent_path());

  ArenaPool pool;
  ProgressBar bar(!quiet);
  RenderCallbacks cb;
  cb.progress = [&](size_t d, size_t t) { bar.update(d, t); };
  if (environment_map) cb.environment = std::make_shared<const PreparedEnvironment>(cfg.environment, *environment_map);
  if (reference) {
    cb.reference = &*reference;
    cb.reference_name = reference_name;
    cb.flip = flip;
  }
  RenderResult r = render_scene(pool, scene, cfg, cb);
  bar.finish();
  r.stats.load_seconds = load_seconds;
  if (reference && !flip) r.stats.flip_note = "flip skipped (--no-flip)";

  write_render_outputs(outputs, r.film, r.stats, cfg);
  if (!quiet) print_summary(r.stats, outputs.image);
  return 0;
}

}  // namespace tessera::cli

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

#ifdef TESSERA_WITH_MPI
#include "cluster/frame_hash.h"
#include "cluster/mpi_frame.h"
#include "core/input_file.h"
#endif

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
  --mpi                 one frame across the ranks of `mpirun -np N tessera
                        render ... --mpi`: every rank loads the scene, rank 0
                        hands out tiles and writes the outputs; the image is
                        bit-identical to one process's (README: Across
                        machines)
  --mpi-timeout S       with --mpi: a rank that holds a tile S seconds
                        without a word (hung, stopped) fails the job, named
                        (default 300; raise it for tiles slower than that)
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

/// What a render reads before it starts: the scene, the reference (unless
/// `with_reference` is false: only rank 0 of an MPI render compares) and the
/// environment map.
struct RenderInputs {
  Scene scene;
  double load_seconds = 0.0;
  std::optional<RgbImage> reference;
  std::string reference_name;
  std::optional<RgbImage> environment_map;
};

RenderInputs load_render_inputs(const std::string& scene_path, const std::string& reference_path,
                                const RenderConfig& cfg, bool with_reference) {
  RenderInputs in;
  const auto t0 = std::chrono::steady_clock::now();
  LoadOptions lo;
  lo.scene_index = cfg.scene_index;
  in.scene = load_gltf_file(scene_path, lo);
  in.load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // --reference is the user's own path; the config's key is confined to the scene's folder.
  if (with_reference && !reference_path.empty()) {
    in.reference = load_reference(reference_path, cfg.width, cfg.height, "--reference");
    in.reference_name = reference_path;
  } else if (with_reference && !cfg.reference.empty()) {
    in.reference = load_config_reference(cfg, std::filesystem::absolute(scene_path).parent_path());
    in.reference_name = cfg.reference;
  }

  in.environment_map = load_environment_map(cfg, std::filesystem::absolute(scene_path).parent_path());
  return in;
}

RenderCallbacks render_callbacks(const RenderInputs& in, const RenderConfig& cfg, ProgressBar& bar, bool flip) {
  RenderCallbacks cb;
  cb.progress = [&](size_t d, size_t t) { bar.update(d, t); };
  if (in.environment_map)
    cb.environment = std::make_shared<const PreparedEnvironment>(cfg.environment, *in.environment_map);
  if (in.reference) {
    cb.reference = &*in.reference;
    cb.reference_name = in.reference_name;
    cb.flip = flip;
  }
  return cb;
}

#ifdef TESSERA_WITH_MPI
void print_cluster_summary(const cluster::ClusterStats& c) {
  std::printf("ranks    %d, tiles per rank", c.ranks);
  for (const uint64_t t : c.rank_tiles) std::printf(" %llu", (unsigned long long)t);
  std::printf(", %.1f MB of tile state sent", double(c.bytes_sent) * 1e-6);
  if (c.link_bytes_per_s > 0.0)
    std::printf(" (link: %.1f us latency, %.2f GB/s)", c.link_latency_s * 1e6, c.link_bytes_per_s * 1e-9);
  std::printf("\n");
}

/// `render --mpi`: every rank loads and checks the same frame; rank 0 writes it.
int render_across_ranks(const std::string& scene_path, const std::string& reference_path, const RenderOutputs& outputs,
                        const RenderConfig& cfg, bool flip, bool quiet, double rank_timeout_s) {
  const cluster::MpiRuntime mpi;
  return cluster::run_on_every_rank(mpi, [&]() -> int {
    if (mpi.root()) check_render_outputs(outputs);
    const RenderInputs in = load_render_inputs(scene_path, reference_path, cfg, mpi.root());
    const std::string scene_bytes = read_input_file(scene_path, scene_path, "scene file", LoadOptions{}.max_file_bytes);
    // Rank 0 names the rank that differs; every rank then leaves through MPI_Finalize.
    const uint64_t hash = cluster::frame_hash(scene_bytes, in.scene, in.environment_map ? &*in.environment_map : nullptr,
                                              cfg.to_json().dump());
    if (cluster::first_mismatching_rank(mpi, hash) >= 0) return 2;
    ArenaPool pool;
    ProgressBar bar(!quiet && mpi.root());
    const RenderCallbacks cb = render_callbacks(in, cfg, bar, flip);
    cluster::FrameResult fr = cluster::render_frame(mpi, pool, in.scene, cfg, cb, rank_timeout_s, /*probe_link=*/true);
    if (!mpi.root()) return 0;
    bar.finish();
    RenderResult& r = *fr.render;
    r.stats.load_seconds = in.load_seconds;
    if (in.reference && !flip) r.stats.flip_note = "flip skipped (--no-flip)";
    write_render_outputs(outputs, r.film, r.stats, cfg, fr.cluster.to_json());
    if (!quiet) {
      print_summary(r.stats, outputs.image);
      print_cluster_summary(fr.cluster);
    }
    return 0;
  });
}
#endif

}  // namespace

int run_render(int argc, char** argv) {
  std::string scene_path, reference_path;
  RenderOutputs outputs;
  ConfigFlags config_flags;
  bool quiet = false, flip = true, mpi = false, mpi_timeout_given = false;
  double mpi_timeout_s = 300.0;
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
    else if (a == "--mpi") mpi = true;
    else if (a == "--mpi-timeout") {
      mpi_timeout_s = parse_number(args.value(), a);
      if (!(mpi_timeout_s > 0.0) || mpi_timeout_s > 1e7)
        throw UsageError("--mpi-timeout expects seconds in (0, 1e7], got " + args.value());
      mpi_timeout_given = true;
    }
    else args.positional(scene_path, " (one scene per render)");
  }
  if (scene_path.empty()) throw UsageError("missing the scene file (see tessera render --help)");
  if (outputs.image.empty()) throw UsageError("missing -o OUT.exr|OUT.png|OUT.jpg (see tessera render --help)");
  if (mpi_timeout_given && !mpi) throw UsageError("--mpi-timeout applies with --mpi only");
  if (!mpi) refuse_ranks_without_mpi("render");
  if (!mpi) check_render_outputs(outputs);  // under --mpi, rank 0 alone writes them
  if (!display_option.empty() && image_format_of(outputs.image) == ImageFormat::Exr)
    throw UsageError(display_option + " applies to .png, .jpg and .jpeg outputs only (an EXR keeps the linear values)");

  const RenderConfig cfg = config_flags.config();
  if (mpi) {
#ifdef TESSERA_WITH_MPI
    return render_across_ranks(scene_path, reference_path, outputs, cfg, flip, quiet, mpi_timeout_s);
#else
    throw UsageError("--mpi is not compiled in: rebuild with MPI installed (Debian: libopenmpi-dev)");
#endif
  }
  const RenderInputs in = load_render_inputs(scene_path, reference_path, cfg, true);

  ArenaPool pool;
  ProgressBar bar(!quiet);
  const RenderCallbacks cb = render_callbacks(in, cfg, bar, flip);
  RenderResult r = render_scene(pool, in.scene, cfg, cb);
  bar.finish();
  r.stats.load_seconds = in.load_seconds;
  if (in.reference && !flip) r.stats.flip_note = "flip skipped (--no-flip)";

  write_render_outputs(outputs, r.film, r.stats, cfg);
  if (!quiet) print_summary(r.stats, outputs.image);
  return 0;
}

}  // namespace tessera::cli

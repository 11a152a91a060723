/// `tessera converge`: error against time for several samplers (the study
/// itself is scheduler/convergence_study.h); this file parses, prints, writes.
#include "tools/cli_args.h"
#include "tools/cli_common.h"
#include "lab/number_format.h"
#include "lab/convergence_study.h"
#include "render/error_metrics.h"
#include "io/gltf_loader.h"
#include "io/output_files.h"
#include "io/reference_image.h"

#include <cstdio>
#include <sstream>

namespace tessera::cli {
namespace {

constexpr const char* kConvergeHelp = R"(usage: tessera converge SCENE --reference REF.exr [options]

Renders the scene with each sampler at 1, 2, 4, 8 ... samples per pixel
(progressively: each image adds to the last) and measures its error against
the reference: MSE and relMSE (eps 0.01), efficiency = 1 / (relMSE * seconds),
and the slope of log relMSE against log seconds (about -1 for plain Monte
Carlo; steeper is better). Points up to --seed-spp average several seeds.
Strata are off (spp [1,1]): the sampler alone places the samples.

options:
  --reference FILE     the reference image (required; the render's size)
  --samplers A,B,...   default halton-owen,halton-permute,halton-none,independent
  --max-seconds S      render time budget per sampler (default 30)
  --seeds N            seeds averaged at low spp (default 4)
  --seed-spp N         average seeds up to this spp (default 8)
  --max-spp N          stop doubling here (default 65536)
  --csv FILE           write the rows as CSV
  --plot FILE.png      log-log plot of relMSE against seconds (matplotlib)
  --config FILE, --set KEY=JSON   the render config, as for tessera render
  -h, --help           this text
)";

}  // namespace

int run_converge(int argc, char** argv) {
  std::string scene_path, reference_path, csv_path, plot_path, config_path;
  std::vector<std::string> sets;
  ConvergenceOptions opt;
  std::string samplers = "halton-owen,halton-permute,halton-none,independent";
  for (ArgCursor args(argc, argv, "converge"); args.next();) {
    const std::string& a = args.arg();
    if (args.help()) {
      std::fputs(kConvergeHelp, stdout);
      return 0;
    } else if (a == "--reference") reference_path = args.value();
    else if (a == "--samplers") samplers = args.value();
    else if (a == "--max-seconds") opt.max_seconds = parse_positive(args.value(), "--max-seconds");
    else if (a == "--seeds") opt.seeds = parse_int(args.value(), "--seeds", 1, 64);
    else if (a == "--seed-spp") opt.multi_seed_max_spp = uint64_t(parse_int(args.value(), "--seed-spp", 1, 1 << 24));
    else if (a == "--max-spp") opt.max_spp = uint64_t(parse_int(args.value(), "--max-spp", 1, 1 << 24));
    else if (a == "--csv") csv_path = args.value();
    else if (a == "--plot") plot_path = args.value();
    else if (a == "--config") config_path = args.value();
    else if (a == "--set") sets.push_back(args.value());
    else args.positional(scene_path);
  }
  if (scene_path.empty()) throw UsageError("missing the scene file (see tessera converge --help)");
  if (reference_path.empty()) throw UsageError("missing --reference REF.exr (see tessera converge --help)");
  for (const std::string& name : split_list(samplers, "--samplers")) {
    const auto t = parse_sampler_type(name);
    if (!t) throw UsageError("--samplers: unknown sampler '" + name + "'");
    opt.samplers.push_back(*t);
  }

  check_optional_output(csv_path, "--csv");
  check_optional_output(plot_path, "--plot");

  const RenderConfig cfg = load_config(config_path, sets);
  LoadOptions lo;
  lo.scene_index = cfg.scene_index;
  const Scene scene = load_gltf_file(scene_path, lo);
  const RgbImage reference = load_reference(reference_path, cfg.width, cfg.height, "--reference");

  std::printf("%-16s %8s %5s %10s %12s %12s %12s %12s\n", "sampler", "spp", "seeds", "seconds", "mse", "relmse",
              "est_relmse", "efficiency");
  ArenaPool pool;
  const std::vector<ConvergenceRow> rows = run_convergence(pool, scene, cfg, reference, opt, [](const ConvergenceRow& r) {
    std::printf("%-16s %8llu %5d %10.3f %12.5g %12.5g %12s %12.5g\n", std::string(sampler_type_name(r.sampler)).c_str(),
                (unsigned long long)r.spp, r.seeds, r.seconds, r.mse, r.relmse,
                r.est_relmse ? format_g(*r.est_relmse).c_str() : "n/a", r.efficiency());
    std::fflush(stdout);
  });

  std::printf("\nfitted log relMSE = slope * log x + c (all points of each sampler; eps %g)\n", kRelMseEpsilon);
  std::printf("%-16s %16s %12s %8s\n", "sampler", "slope vs seconds", "slope vs spp", "points");
  for (const SamplerSlopes& s : convergence_slopes(rows))
    std::printf("%-16s %16.3f %12.3f %8zu\n", std::string(sampler_type_name(s.sampler)).c_str(), s.vs_seconds.slope,
                s.vs_spp.slope, s.vs_seconds.points);

  std::ostringstream csv;
  csv << "sampler,spp,seeds,seconds,mse,relmse,est_relmse,efficiency\n";
  for (const ConvergenceRow& r : rows)
    csv << sampler_type_name(r.sampler) << ',' << r.spp << ',' << r.seeds << ',' << format_g(r.seconds) << ','
        << format_g(r.mse) << ',' << format_g(r.relmse) << ',' << (r.est_relmse ? format_g(*r.est_relmse) : "") << ','
        << format_g(r.efficiency()) << '\n';
  if (!csv_path.empty()) {
    StagedOutputs out;
    out.stage_text(csv_path, csv.str());
    out.commit();
    std::printf("wrote %s\n", csv_path.c_str());
  }
  if (!plot_path.empty()) draw_plot("plot_convergence.py", csv.str(), plot_path);
  return 0;
}

}  // namespace tessera::cli

#pragma once
/// The numerical-stability cases, as plain functions shared by the
/// `tessera stability` command and the tests/lab/stability_*_test suites:
/// each runs one stiff or extreme case, measures its figure and judges it
/// against the check of the stability table (README).
#include "render/film.h"
#include "render/render_config.h"
#include "scheduler/render_stats.h"
#include "scene/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace tessera::stability {

/// One line of the stability table.
struct Row {
  std::string name;
  std::string check;
  std::string figure;
  bool pass = false;
};

// --- rendering helpers ------------------------------------------------------

struct RenderOutcome {
  Film film;
  RenderStats stats;
  dvec3 mean{0.0};        ///< mean RGB over the image
  double luminance = 0.0;  ///< luminance of `mean`
  [[nodiscard]] uint64_t nonfinite() const { return stats.counters.nonfinite_samples; }
};

/// Renders with a process-wide arena pool.
[[nodiscard]] RenderOutcome render(const Scene& scene, const RenderConfig& cfg);

/// Relative difference |a − b| / |b|.
[[nodiscard]] double rel_diff(double a, double b);

// --- geometry ---------------------------------------------------------------

struct ClosedMeshResult {
  float scale = 1.0f;
  uint64_t rays = 0;            ///< rays from inside the closed mesh
  uint64_t misses = 0;          ///< of those, rays that found no hit (a leak)
  uint64_t spawned = 0;         ///< secondary rays spawned inwards at hits inside a face or edge
  uint64_t spawned_misses = 0;  ///< of those, rays that escaped
  uint64_t self_hits = 0;       ///< spawned rays (any) that hit the triangle they left
  uint64_t vertex_spawned = 0;  ///< secondary rays spawned at hits exactly on a vertex
  uint64_t vertex_spawned_misses = 0;  ///< of those, rays that escaped (grazing a neighbour face)
  uint64_t prim_sum = 0;  ///< sum of the primitive ids hit, first and spawned rays: a checksum of the random streams
  double seconds = 0.0;
  [[nodiscard]] bool pass() const { return misses == 0 && spawned_misses == 0 && self_hits == 0; }
  [[nodiscard]] Row row() const;
};

/// `rays` rays from random points inside a closed icosphere of radius
/// `scale` (5,120 triangles): from the centre, from just inside a face and
/// from anywhere inside; uniform, axis-parallel (with ±0 components) and
/// vertex-aimed directions. At each hit a ray is spawned back inwards with
/// offset_ray_origin. Runs on 2 threads with FTZ/DAZ on, as render threads do;
/// the result does not depend on the thread count.
[[nodiscard]] ClosedMeshResult closed_mesh_rays(float scale, uint64_t rays, uint64_t seed = 1);

struct SharedEdgeResult {
  vec3 offset{0.0f};
  uint64_t rays = 0;
  uint64_t misses = 0;         ///< rays no triangle claimed (brute force over all triangles)
  uint64_t double_counts = 0;  ///< rays more than one triangle claimed
  uint64_t accel_misses = 0;   ///< closest-hit queries through the BVH that found nothing
  [[nodiscard]] bool pass() const { return misses == 0 && double_counts == 0 && accel_misses == 0; }
  [[nodiscard]] Row row() const;
};

/// Rays aimed exactly at the interior vertices and at points on the shared
/// edges of a 24 × 24 height grid placed at `offset`: straight down and up
/// (axis-parallel: exact zeros in the edge functions) and oblique. Every ray
/// crosses the surface once, so exactly one triangle must claim it.
[[nodiscard]] SharedEdgeResult shared_edge_rays(vec3 offset, uint64_t seed = 1);

// --- cornell-bunny variants ------------------------------------------------

/// Render settings of the cornell-bunny cases (small, for seconds-long runs).
struct CornellSettings {
  std::string scene_dir = "scenes";
  int size = 48;
  int spp = 6;  ///< per axis
  int max_depth = 6;
  int threads = 2;
  [[nodiscard]] RenderConfig config() const;
};

struct CornellBase {
  CornellSettings settings;
  RenderOutcome outcome;
};
/// The untranslated, unscaled reference render.
[[nodiscard]] CornellBase cornell_base(const CornellSettings& s);

struct PlacementResult {
  std::string what;  ///< "translated by 1e5" …
  double factor = 0.0;
  bool rebased = true;      ///< the loader's camera-relative rebase was allowed
  double mean = 0.0, base = 0.0;  ///< luminance of the image mean
  double diff = 0.0;        ///< relative difference to the base
  uint64_t nonfinite = 0;
  double tolerance = 0.01;
  [[nodiscard]] bool pass() const { return diff <= tolerance && nonfinite == 0; }
  [[nodiscard]] Row row() const;
};

/// cornell-bunny with every root node (camera too) under a translation by
/// (f, f, f), through the loader (`rebase`: allow its camera-relative rebase).
[[nodiscard]] PlacementResult translated_cornell(const CornellBase& base, double f, bool rebase = true);
/// cornell-bunny with every root node (camera too) under a uniform scale f.
[[nodiscard]] PlacementResult scaled_cornell(const CornellBase& base, double f);

struct OrthoResult {
  double mean = 0.0, twin_mean = 0.0, diff = 0.0;
  double box_tests_per_ray = 0.0, twin_box_tests_per_ray = 0.0;
  double seconds = 0.0, twin_seconds = 0.0;
  uint64_t nonfinite = 0;
  [[nodiscard]] bool pass() const {
    return diff <= 0.01 && nonfinite == 0 && box_tests_per_ray <= 1.25 * twin_box_tests_per_ray;
  }
  [[nodiscard]] Row row() const;
};
/// An orthographic camera looking straight down −z into the box (every
/// primary ray axis-parallel) against a twin tilted by 1e-4 rad about x and y.
[[nodiscard]] OrthoResult orthographic_cornell(const CornellSettings& s);

struct DegenerateResult {
  uint64_t injected = 0, dropped = 0;
  bool warned = false;
  bool identical = false;      ///< film bit-identical to the clean scene's
  bool raw_identical = false;  ///< same, with finite degenerates given to the BVH directly
  uint64_t nonfinite = 0;
  [[nodiscard]] bool pass() const {
    return dropped == injected && warned && identical && raw_identical && nonfinite == 0;
  }
  [[nodiscard]] Row row() const;
};
/// Zero-area, collinear, repeated-vertex, NaN and Inf triangles injected in
/// front of the camera; the image must equal the clean scene's.
[[nodiscard]] DegenerateResult degenerate_cornell(const CornellBase& base);

struct CameraResult {
  std::string what;
  double mean = 0.0;
  double reference = -1.0;  ///< comparable render's mean (−1: none)
  uint64_t nonfinite = 0;
  bool finite = false;  ///< every film pixel finite
  [[nodiscard]] bool pass() const { return finite && nonfinite == 0; }
  [[nodiscard]] Row row() const;
};
/// Camera inside the bunny.
[[nodiscard]] CameraResult camera_inside_mesh(const CornellSettings& s);
/// Camera 1e6 away looking at the box through a narrow field of view;
/// reference: an orthographic render of the same view.
[[nodiscard]] CameraResult camera_far_away(const CornellSettings& s, double distance = 1e6);

// --- shading ----------------------------------------------------------------

struct FurnaceResult {
  float albedo = 0.0f;
  int depth = 0;
  int rr_depth = 0;
  double mean = 0.0, expected = 0.0, rel_err = 0.0, rel_se = 0.0;
  uint64_t samples = 0;
  uint64_t nonfinite = 0;
  double seconds = 0.0;
  [[nodiscard]] bool pass() const { return rel_err <= 0.005 && nonfinite == 0; }
  [[nodiscard]] Row row() const;
};
/// Closed box of albedo ρ emitting Le: mean must be Le·Σ_{k≤depth} ρ^k.
[[nodiscard]] FurnaceResult furnace(float albedo, int depth, int rr_depth, int size, int spp, int threads = 2);
/// The same with any config (image size, spp, depth, RR, light samples …).
[[nodiscard]] FurnaceResult furnace(float albedo, const RenderConfig& cfg);
/// The table's fixed-depth furnace: 32x32, 9 spp, no Russian roulette
/// (halton-owen up to depth 10; deeper paths use the independent sampler,
/// whose cost does not grow with the dimension).
[[nodiscard]] FurnaceResult furnace_fixed_depth(float albedo, int depth);
/// The table's Russian-roulette furnace at max_depth `depth`: RR from depth
/// 5, enough samples for a standard error near 0.15% (path lengths, hence
/// the variance, grow as 1/(1 − ρ)). Slow for ρ ≥ 0.99: seconds each.
[[nodiscard]] FurnaceResult furnace_roulette(float albedo, int depth);
/// Closed form Le·Σ_{k=0..depth} ρ^k.
[[nodiscard]] double furnace_expected(double albedo, int depth, double le);

struct TinyLightResult {
  float factor = 1e-4f;
  double mean = 0.0;   ///< the tiny light
  double plain = 0.0;  ///< the scene's own light
  double small = 0.0;  ///< a light 1e-2 the size (same power): physically a point light too
  double diff = 0.0, diff_small = 0.0;
  double masked_fraction = 0.0;  ///< pixels left out: they see the plain light itself
  uint64_t nonfinite = 0;
  [[nodiscard]] bool pass() const { return diff <= 0.01 && diff_small <= 0.0025 && nonfinite == 0; }
  [[nodiscard]] Row row() const;
};
/// The ceiling light shrunk to `factor` of its size with 1/factor² times the
/// radiance (same power) against the plain light, over the pixels that do not
/// see the plain light directly (a sub-pixel light is never seen by a camera
/// ray). A small light differs from the plain one physically (it is nearly a
/// point source: harder shadows, ~0.7% brighter here); against a light 1e-2
/// the size, which is the same point source to 1e-4, the difference is
/// numerical only.
[[nodiscard]] TinyLightResult tiny_light(const CornellSettings& s, float factor = 1e-4f);

// --- limits -----------------------------------------------------------------

struct LimitResult {
  std::string what, check, figure;
  bool pass = false;
  [[nodiscard]] Row row() const { return {what, check, figure, pass}; }
};
/// max_depth 0, 1 and 10,000 in the furnace.
[[nodiscard]] std::vector<LimitResult> depth_limits();
/// spp 2^k on a 1x1 image (furnace, closed form).
[[nodiscard]] LimitResult spp_on_one_pixel(int log2_spp);
/// Samples at indices past 2^32 differ from the low ones (no wrap) for every sampler.
[[nodiscard]] LimitResult sample_index_wrap();
/// Dimensions past the prime table stay in [0,1), uniform and uncorrelated with low ones.
[[nodiscard]] LimitResult deep_dimensions();
/// Images of width/height 1, 7 and 8192 (one row / column).
[[nodiscard]] std::vector<LimitResult> image_sizes();
/// More threads than tiles: same image as one thread.
[[nodiscard]] LimitResult threads_over_tiles();
/// An n × n 1-spp render of a tiny scene: peak RSS measured (getrusage).
[[nodiscard]] LimitResult big_image(int n);

/// Every case at the command's sizes, in table order. `slow` adds the
/// 8192x8192 render and the depth-1000 Russian-roulette furnaces.
[[nodiscard]] std::vector<Row> run_all(const std::string& scene_dir, bool slow);

/// The rows as a markdown table (case, check, figure, result).
[[nodiscard]] std::string markdown(const std::vector<Row>& rows);

}  // namespace tessera::stability

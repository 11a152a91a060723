#include "bench/tlas_model_bench.h"

#include "accel/accel.h"
#include "bench/bench_util.h"
#include "core/pcg32.h"
#include "accel/tlas.h"

#include <chrono>
#include <cstdio>

namespace tessera::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct Sample {
  size_t boxes;
  double visits_predicted;
  double visits_measured;
  double entries_predicted;  ///< instance boxes a ray pierces: Σ area / root area
  double list_ns, tlas_ns;
};

/// One TLAS query as InstanceAccel makes it (the wide TLAS takes the ray's
/// precomputed node form).
template <class Isa, class Fn>
bool tlas_closest(const Bvh2Tlas& t, const Ray& r, float& tmax, TraversalCounters& c, Fn&& fn) {
  return t.closest<Isa>(r, tmax, c, fn);
}
template <class Isa, int N, class Fn>
bool tlas_closest(const WideTlas<N>& t, const Ray& r, float& tmax, TraversalCounters& c, Fn&& fn) {
  return t.template closest<Isa>(NodeRay<N, Isa>(r.origin(), r.inv_direction(), 0.0f), tmax, c, fn);
}

template <class Tlas, class Isa>
Sample measure(size_t k, const std::vector<Ray>& rays, int runs, uint64_t seed) {
  Pcg32 rng(seed, 1);
  std::vector<AABB> boxes(k);
  const float size = 0.5f / std::cbrt(float(k));
  for (AABB& b : boxes) {
    const vec3 c(rng.next_float(), rng.next_float(), rng.next_float());
    b.lo = c - size * vec3(rng.next_float(), rng.next_float(), rng.next_float());
    b.hi = c + size * vec3(rng.next_float(), rng.next_float(), rng.next_float());
  }
  const Tlas tlas(boxes);
  std::vector<double> list_s, tlas_s;
  uint64_t sink = 0;
  uint64_t node_tests = 0;
  for (int run = 0; run < runs; ++run) {
    // The list loop as InstanceAccel runs it: every box, entering the hit ones.
    double t0 = thread_cpu_seconds();
    for (const Ray& r : rays)
      for (uint32_t i = 0; i < boxes.size(); ++i) {
        float te;
        if (slab_test(boxes[i], r, te)) sink += i;
      }
    list_s.push_back(thread_cpu_seconds() - t0);
    TraversalCounters tc;
    t0 = thread_cpu_seconds();
    for (const Ray& r : rays) {
      float tmax = r.tmax;
      tlas_closest<Isa>(tlas, r, tmax, tc, [&](uint32_t i, float&) {
        sink += i;
        return false;
      });
    }
    tlas_s.push_back(thread_cpu_seconds() - t0);
    node_tests = tc.box_tests;
  }
  const double nr = double(rays.size());
  // Keep the loops observable so the compiler cannot drop them.
  asm volatile("" : : "r"(sink) : "memory");
  AABB root;
  for (const AABB& b : boxes) root.extend(b);
  double entries = 0.0;
  for (const AABB& b : boxes) entries += double(b.half_area()) / double(root.half_area());
  return {k, tlas.expected_node_visits(), double(node_tests) / nr, entries, median(list_s) / nr * 1e9,
          median(tlas_s) / nr * 1e9};
}

template <class Tlas, class Isa>
nlohmann::json fit(const char* name, int width, const std::vector<Ray>& rays, int runs) {
  std::vector<Sample> samples;
  for (size_t k : {2, 4, 7, 16, 64, 256, 1024}) samples.push_back(measure<Tlas, Isa>(k, rays, runs, 7 + k));
  // list: ns per box (over all box counts); TLAS: y = a + b·visits by least
  // squares. (The instances a ray reaches cost both sides alike, and across
  // box counts they grow with the visits, so they are not a separate term.)
  double box_sum = 0, n_sum = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const Sample& s : samples) {
    box_sum += s.list_ns;
    n_sum += double(s.boxes);
    sx += s.visits_predicted;
    sy += s.tlas_ns;
    sxx += s.visits_predicted * s.visits_predicted;
    sxy += s.visits_predicted * s.tlas_ns;
  }
  const double m = double(samples.size());
  const double b = (m * sxy - sx * sy) / (m * sxx - sx * sx);
  const double a = (sy - b * sx) / m;
  nlohmann::json pts = nlohmann::json::array();
  for (const Sample& s : samples)
    pts.push_back({{"boxes", s.boxes},
                   {"visits_predicted", s.visits_predicted},
                   {"visits_measured", s.visits_measured / double(width)},
                   {"entries_predicted", s.entries_predicted},
                   {"list_ns", s.list_ns},
                   {"tlas_ns", s.tlas_ns},
                   {"tlas_ns_model", a + b * s.visits_predicted}});
  return {{"accel", name},
          {"list_box_ns", box_sum / n_sum},
          {"tlas_ray_ns", a},
          {"tlas_node_ns", b},
          {"samples", pts}};
}

}  // namespace

nlohmann::json run_tlas_model_bench(size_t count, int runs) {
  Pcg32 rng(1234, 2);
  std::vector<Ray> rays(count);
  for (Ray& r : rays) {
    const vec3 o(rng.next_float(), rng.next_float(), rng.next_float());
    const float z = 1.0f - 2.0f * rng.next_float();
    const float phi = 2.0f * kPi * rng.next_float();
    const float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
    // Rays end where a real ray would find geometry: at a random distance up
    // to the box's diagonal (so the TLAS's culling by the closest hit counts).
    r = Ray(o, vec3(s * std::cos(phi), s * std::sin(phi), z), 0.05f + 1.7f * rng.next_float());
  }
  RendererFpMode fp;
  nlohmann::json out{{"cpu", cpu_model()}, {"rays", count}, {"runs", runs}};
  out["accels"] = {fit<Bvh2Tlas, isa::Scalar>("bvh2", 2, rays, runs), fit<WideTlas<4>, BestIsa<4>>("bvh4", 4, rays, runs),
                   fit<WideTlas<8>, BestIsa<8>>("bvh8", 8, rays, runs)};
  for (auto& e : out["accels"]) {
    const TlasCostModel m = tlas_cost_model(*parse_accel_type(e["accel"].get<std::string>()));
    e["compiled_in"] = {{"list_box_ns", m.list_box_ns}, {"tlas_ray_ns", m.tlas_ray_ns}, {"tlas_node_ns", m.tlas_node_ns}};
  }
  return out;
}

std::string tlas_model_table(const nlohmann::json& j) {
  std::string s = "TLAS cost model, 1 thread, " + j["cpu"].get<std::string>() + "\n";
  char buf[300];
  for (const auto& e : j["accels"]) {
    std::snprintf(buf, sizeof buf, "%s: list %.2f ns/box, tlas %.2f ns/ray + %.2f ns/visit (compiled in: %.2f, %.2f + %.2f)\n",
                  e["accel"].get<std::string>().c_str(), e["list_box_ns"].get<double>(), e["tlas_ray_ns"].get<double>(),
                  e["tlas_node_ns"].get<double>(), e["compiled_in"]["list_box_ns"].get<double>(),
                  e["compiled_in"]["tlas_ray_ns"].get<double>(), e["compiled_in"]["tlas_node_ns"].get<double>());
    s += buf;
    for (const auto& p : e["samples"]) {
      std::snprintf(buf, sizeof buf,
                    "  %5zu boxes: visits %.2f (measured %.2f), entries %.2f, list %.1f ns, tlas %.1f ns (fit %.1f)\n",
                    p["boxes"].get<size_t>(), p["visits_predicted"].get<double>(), p["visits_measured"].get<double>(),
                    p["entries_predicted"].get<double>(),
                    p["list_ns"].get<double>(), p["tlas_ns"].get<double>(), p["tlas_ns_model"].get<double>());
      s += buf;
    }
  }
  return s;
}

}  // namespace tessera::bench

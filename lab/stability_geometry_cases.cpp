// Geometry cases: rays that must not leak through a closed mesh, nor through
// (or twice through) the shared edges and vertices of an open one.
#include "accel/accel.h"
#include "core/denormals.h"
#include "core/pcg32.h"
#include "lab/stability_cases.h"
#include "lab/stability_format.h"
#include "lab/stability_scenes.h"
#include "shading/surface_interaction.h"
#include "accel/triangle_intersect.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <map>

namespace tessera::stability {
namespace {

vec3 uniform_sphere(Pcg32& rng) {
  const float z = 1.0f - 2.0f * rng.next_float();
  const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  const float phi = 2.0f * kPi * rng.next_float();
  return {r * std::cos(phi), r * std::sin(phi), z};
}

/// ±1 on one axis, ±0 (random signs) on the others: 1/d is ±inf there.
vec3 axis_direction(Pcg32& rng) {
  vec3 d;
  for (int k = 0; k < 3; ++k) d[k] = (rng.next_u32() & 1) ? 0.0f : -0.0f;
  const int axis = int(rng.next_u32() % 3);
  d[axis] = (rng.next_u32() & 1) ? 1.0f : -1.0f;
  return d;
}

}  // namespace

ClosedMeshResult closed_mesh_rays(float scale, uint64_t rays, uint64_t seed) {
  std::vector<Mesh> ms;
  ms.push_back(icosphere(4, scale));
  const Scene scene = scene_of(std::move(ms));
  const Mesh& mesh = scene.meshes[0];
  const Accel accel(scene, TlasMode::Off);
  constexpr uint64_t kChunk = 1 << 16;
  const uint64_t chunks = (rays + kChunk - 1) / kChunk;
  std::vector<ClosedMeshResult> part(chunks);
  const auto t0 = std::chrono::steady_clock::now();
  // Chunks own their random streams, so the counts are the same on any number of threads.
  tbb::task_arena(2).execute([&] {
    tbb::parallel_for(uint64_t(0), chunks, [&](uint64_t chunk) {
      const DenormalsOff ftz;  // as on render threads
      Pcg32 rng(seed, 2 * chunk + 1);
      TraceCounters c;
      ClosedMeshResult& r = part[chunk];
      for (uint64_t i = chunk * kChunk; i < std::min(rays, (chunk + 1) * kChunk); ++i) {
        vec3 o;
        switch (i % 8) {
          case 0: o = vec3(0.0f); break;  // the centre
          case 1: {                       // just inside a random face (1e-6 of the radius)
            const uvec3 t = mesh.triangles[rng.next_u32() % mesh.triangles.size()];
            const double u = rng.next_float(), v = rng.next_float();
            const double su = std::sqrt(u);
            const dvec3 p = (1.0 - su) * dvec3(mesh.positions[t.x]) + su * (1.0 - v) * dvec3(mesh.positions[t.y]) +
                            su * v * dvec3(mesh.positions[t.z]);
            o = vec3(p * (1.0 - 1e-6));
            break;
          }
          default:  // uniform in the ball of 0.9 × the radius
            o = 0.9f * scale * std::cbrt(rng.next_float()) * uniform_sphere(rng);
        }
        vec3 d;
        const int kind = int((i / 8) % 4);  // independent of the origin kind
        switch (kind) {
          case 0: d = axis_direction(rng); break;
          case 1: d = mesh.positions[rng.next_u32() % mesh.positions.size()] - o; break;  // exactly through a vertex
          default: d = uniform_sphere(rng);
        }
        if (d == vec3(0.0f)) d = vec3(0.0f, 0.0f, 1.0f);
        ++r.rays;
        Ray ray(o, d);
        SurfaceHit hit;
        if (!accel.intersect(ray, hit, c)) {
          ++r.misses;
          continue;
        }
        // Spawn back inwards from the hit (front faces point out): the new ray
        // must neither hit the triangle it left nor start outside the mesh.
        const SurfaceInteraction si = make_interaction(mesh, scene.instances[0], hit);
        const vec3 n_in = -si.ng;
        vec3 w = (i % 3 == 0) ? axis_direction(rng) : uniform_sphere(rng);
        if (glm::dot(w, n_in) < 0.0f) w = -w;
        if (!(glm::dot(w, n_in) > 0.0f)) w = n_in;
        Ray next(offset_ray_origin(si.p, si.p_error, n_in, w), w);
        SurfaceHit h2;
        r.prim_sum += hit.prim;
        const bool from_vertex = kind == 1;
        ++(from_vertex ? r.vertex_spawned : r.spawned);
        if (!accel.intersect(next, h2, c)) ++(from_vertex ? r.vertex_spawned_misses : r.spawned_misses);
        else {
          r.prim_sum += h2.prim;
          if (h2.prim == hit.prim) ++r.self_hits;
        }
      }
    });
  });
  ClosedMeshResult r;
  r.scale = scale;
  for (const ClosedMeshResult& p : part) {
    r.rays += p.rays;
    r.misses += p.misses;
    r.spawned += p.spawned;
    r.spawned_misses += p.spawned_misses;
    r.self_hits += p.self_hits;
    r.vertex_spawned += p.vertex_spawned;
    r.vertex_spawned_misses += p.vertex_spawned_misses;
    r.prim_sum += p.prim_sum;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

Row ClosedMeshResult::row() const {
  return {"rays from inside a closed icosphere (5,120 triangles), radius " + sci(scale),
          "0 misses; rays spawned back inwards: 0 self-hits, 0 escapes",
          count(misses) + " misses / " + count(rays) + " rays; spawned: " + count(self_hits) + " self-hits, " +
              count(spawned_misses) + " escapes / " + count(spawned + vertex_spawned) + " (spawned exactly at a vertex: " +
              count(vertex_spawned_misses) + " / " + count(vertex_spawned) + " escape, grazing a neighbour face)",
          pass()};
}

SharedEdgeResult shared_edge_rays(vec3 offset, uint64_t seed) {
  const DenormalsOff ftz;
  constexpr int n = 24;
  const float step = 0.1f;
  std::vector<Mesh> ms;
  ms.push_back(height_grid(n, step, offset + vec3(0.37f, -1.21f, 0.05f), 0.004f, seed));
  const Scene scene = scene_of(std::move(ms));
  const Mesh& mesh = scene.meshes[0];
  const Accel accel(scene, TlasMode::Off);

  // Targets: interior vertices (full fans) and points on edges shared by two triangles.
  std::vector<vec3> targets;
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) targets.push_back(mesh.positions[size_t(j * (n + 1) + i)]);
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const uvec3& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) edges[std::minmax(t[k], t[(k + 1) % 3])]++;
  }
  for (const auto& [e, uses] : edges) {
    if (uses != 2) continue;
    const vec3 a = mesh.positions[e.first], b = mesh.positions[e.second];
    for (float t : {0.5f, 0.25f, 0.7f}) targets.push_back(a + t * (b - a));
  }

  Pcg32 rng(seed, 5);
  SharedEdgeResult r;
  r.offset = offset;
  TraceCounters c;
  auto shoot = [&](const vec3& o, const vec3& d) {
    const WatertightRay wr(o, d);
    int claims = 0;
    for (const uvec3& t : mesh.triangles) {
      TriangleHit th;
      claims += intersect_triangle(wr, mesh.positions[t.x], mesh.positions[t.y], mesh.positions[t.z], kInfinity, th);
    }
    ++r.rays;
    if (claims == 0) ++r.misses;
    if (claims > 1) ++r.double_counts;
    Ray ray(o, d);
    SurfaceHit hit;
    if (!accel.intersect(ray, hit, c)) ++r.accel_misses;
  };
  for (const vec3& target : targets) {
    shoot(target + vec3(0.0f, 0.0f, 1.0f), vec3(0.0f, 0.0f, -1.0f));  // axis-parallel, exactly over the target
    shoot(target - vec3(0.0f, 0.0f, 1.0f), vec3(0.0f, 0.0f, 1.0f));
    for (int k = 0; k < 4; ++k) {
      const float el = glm::radians(35.0f + 55.0f * rng.next_float());
      const float az = 2.0f * kPi * rng.next_float();
      const vec3 w(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const vec3 o = target + (k % 2 ? 0.5f : -0.5f) * w;
      shoot(o, target - o);
    }
  }
  return r;
}

Row SharedEdgeResult::row() const {
  const bool far = offset != vec3(0.0f);
  return {std::string("rays aimed exactly at shared edges and vertices of a grid mesh") +
              (far ? " placed at " + sci(offset.x) : ""),
          "0 misses, 0 double counts",
          count(misses) + " misses, " + count(double_counts) + " double counts / " + count(rays) + " rays (BVH: " +
              count(accel_misses) + " misses)",
          pass()};
}

}  // namespace tessera::stability

#include "bench/embree_tracer.h"

#include <embree3/rtcore.h>

#include <chrono>
#include <limits>
#include <stdexcept>

namespace tessera::bench {

struct EmbreeTracer::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<RTCScene> children;
  ~Impl() {
    for (RTCScene s : children) rtcReleaseScene(s);
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

/// One triangle geometry with `mesh`'s triangles, vertices mapped by `m`.
void add_mesh(RTCDevice dev, RTCScene scene, const Mesh& mesh, const mat4* m) {
  RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const vec3 p = m ? vec3(*m * vec4(mesh.positions[i], 1.0f)) : mesh.positions[i];
    v[3 * i] = p.x;
    v[3 * i + 1] = p.y;
    v[3 * i + 2] = p.z;
  }
  auto* idx = static_cast<uint32_t*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), mesh.triangles.size()));
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    idx[3 * i] = mesh.triangles[i].x;
    idx[3 * i + 1] = mesh.triangles[i].y;
    idx[3 * i + 2] = mesh.triangles[i].z;
  }
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
}

}  // namespace

EmbreeTracer::EmbreeTracer(const Scene& scene, Layout layout) : impl_(std::make_unique<Impl>()), layout_(layout) {
  const auto t0 = std::chrono::steady_clock::now();
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("embree: rtcNewDevice failed");
  impl_->scene = rtcNewScene(impl_->device);
  if (layout == Layout::Flat) {
    for (const Instance& inst : scene.instances)
      add_mesh(impl_->device, impl_->scene, scene.meshes[inst.mesh], inst.identity ? nullptr : &inst.to_world);
  } else {
    impl_->children.assign(scene.meshes.size(), nullptr);
    for (const Instance& inst : scene.instances) {
      RTCScene& child = impl_->children[inst.mesh];
      if (!child) {
        child = rtcNewScene(impl_->device);
        add_mesh(impl_->device, child, scene.meshes[inst.mesh], nullptr);
        rtcCommitScene(child);
      }
      RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(g, child);
      rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &inst.to_world[0][0]);
      rtcCommitGeometry(g);
      rtcAttachGeometry(impl_->scene, g);
      rtcReleaseGeometry(g);
    }
    std::erase(impl_->children, nullptr);
  }
  rtcCommitScene(impl_->scene);
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

EmbreeTracer::~EmbreeTracer() = default;

bool EmbreeTracer::intersect(const RecordedRay& r, float& t) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = r.origin.x;
  rh.ray.org_y = r.origin.y;
  rh.ray.org_z = r.origin.z;
  rh.ray.dir_x = r.direction.x;
  rh.ray.dir_y = r.direction.y;
  rh.ray.dir_z = r.direction.z;
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = r.tmax;
  rh.ray.mask = 0xffffffffu;
  rh.ray.flags = 0;
  rh.ray.time = 0.0f;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  t = rh.ray.tfar;
  return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
}

bool EmbreeTracer::occluded(const RecordedRay& r) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray;
  ray.org_x = r.origin.x;
  ray.org_y = r.origin.y;
  ray.org_z = r.origin.z;
  ray.dir_x = r.direction.x;
  ray.dir_y = r.direction.y;
  ray.dir_z = r.direction.z;
  ray.tnear = 0.0f;
  ray.tfar = r.tmax;
  ray.mask = 0xffffffffu;
  ray.flags = 0;
  ray.time = 0.0f;
  rtcOccluded1(impl_->scene, &ctx, &ray);
  return ray.tfar == -std::numeric_limits<float>::infinity();
}

std::string EmbreeTracer::version() { return RTC_VERSION_STRING; }

}  // namespace tessera::bench

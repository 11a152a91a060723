#include "accel/accel.h"

#include "accel/instance_accel_build.h"

#include <chrono>
#include <cstdio>

namespace tessera {
namespace {

using Clock = std::chrono::steady_clock;
using detail::seconds_since;

std::string fmt(const char* f, double a, double b, double c) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

// Cost model constants, ns per ray, measured with `tessera bench tlas-model`
// (synthetic instance boxes, 50k random rays of random length, thread CPU
// time, median of 5, two runs agreeing within 5%; "Intel(R) Xeon(R)
// Processor" (Sapphire-Rapids class), 1 thread, g++ 12 -O3 -march=native).
// The list pays one scalar slab test per instance: 4.9 ns. The TLAS pays a
// fixed part plus a cost per node visit, the visits estimated by the SAH
// probabilities (node area over root area, summed); least-squares fits over
// 2-1,024 boxes: bvh2 4.6 + 21.3/visit, bvh4 −5.2 + 17.3/visit, bvh8
// −4.4 + 18.6/visit (a visit includes pushing the children it reaches). The
// cost of entering BLASes is left out of both: the TLAS, nearest first with
// culling, enters at most as many as the list, so leaving it out only
// favours the list. Checked with `tessera bench traverse --tlas both`:
// cornell-bunny (7 instances) — list faster for bvh2, TLAS for bvh8, and for
// bvh4 the TLAS 0-20% faster while the model still picks the list (its one
// miss); bunny-field (1,026) — TLAS faster by far for all three.
TlasCostModel tlas_cost_model(AccelType type) {
  switch (type) {
    case AccelType::Bvh2: return {4.9, 4.6, 21.3};
    case AccelType::Bvh4: return {4.9, -5.2, 17.3};
    case AccelType::Bvh8: return {4.9, -4.4, 18.6};
  }
  return {4.9, 0.0, 20.0};
}

bool tlas_cost_model_prefers_tlas(AccelType type, size_t n, double node_visits, AccelInfo& info) {
  if (n < 2) {
    // One box: a TLAS has nothing to cull that the instance box does not.
    info.tlas_reason = "auto: " + std::to_string(n) + " instance: linear list (nothing for a TLAS to cull)";
    return false;
  }
  const TlasCostModel m = tlas_cost_model(type);
  info.tlas_cost_list_ns = double(n) * m.list_box_ns;
  info.tlas_cost_tlas_ns = m.tlas_ray_ns + node_visits * m.tlas_node_ns;
  const bool tlas = info.tlas_cost_tlas_ns < info.tlas_cost_list_ns;
  info.tlas_reason = "auto: " + std::to_string(n) + " instances, cost model " +
                     fmt("list %.1f ns vs tlas %.1f ns per ray (%.2f node visits)", info.tlas_cost_list_ns,
                         info.tlas_cost_tlas_ns, node_visits) +
                     (tlas ? ": built a TLAS" : ": linear list is cheaper");
  return tlas;
}

template class InstanceAccel<Blas, Bvh2Tlas, isa::Scalar>;
template class InstanceAccel<WideBlas<4>, WideTlas<4>, isa::Scalar>;
template class InstanceAccel<WideBlas<8>, WideTlas<8>, isa::Scalar>;
#if defined(__SSE2__)
template class InstanceAccel<WideBlas<4>, WideTlas<4>, isa::Sse>;
#endif
#if defined(__AVX2__)
template class InstanceAccel<WideBlas<8>, WideTlas<8>, isa::Avx2>;
#endif
#if defined(__AVX512F__) && defined(__AVX512VL__)
template class InstanceAccel<WideBlas<8>, WideTlas<8>, isa::Avx512>;
#endif

Accel::Accel(const Scene& scene, TlasMode mode, AccelType type) {
  const auto t0 = Clock::now();
  info_.accel = type;
  switch (type) {
    case AccelType::Bvh2:
      info_.isa = isa::Scalar::name;
      bvh2_ = std::make_unique<Bvh2Accel>(scene, mode, info_);
      break;
    case AccelType::Bvh4:
      info_.isa = BestIsa<4>::name;
      bvh4_ = std::make_unique<WideAccel<4>>(scene, mode, info_);
      break;
    case AccelType::Bvh8:
      info_.isa = BestIsa<8>::name;
      bvh8_ = std::make_unique<WideAccel<8>>(scene, mode, info_);
      break;
  }
  info_.build_seconds = seconds_since(t0);
}

Accel::~Accel() = default;
Accel::Accel(Accel&&) noexcept = default;
Accel& Accel::operator=(Accel&&) noexcept = default;

}  // namespace tessera

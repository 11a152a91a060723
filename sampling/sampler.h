#pragma once
/// Sampler selection. Samplers are concrete types, not a virtual interface:
/// with_sampler() builds the one a SamplerSetup names and hands it to a
/// generic callable, so the integrator is instantiated once per sampler type
/// and its inner loop makes only direct, inlinable calls.
///
/// Every concrete sampler S satisfies PixelSampler:
///   S(const SamplerSetup&)                 may build shared read-only tables
///   copyable                               cheap: tables are shared_ptr<const>
///   start_pixel_sample(pixel, index, dim)  next get*() returns dimension max(2, dim)
///   float get1d()                          next dimension, in [0,1)
///   vec2 get2d()                           next two dimensions, in [0,1)^2
///   vec2 get_pixel2d()                     film offset in the pixel (dims 0, 1), [0,1)^2
/// Each value is a pure function of (seed, pixel, sample index, dimension):
/// no state survives start_pixel_sample(), so any thread may render any
/// sample in any order and get identical results.
#include "sampling/halton_sampler.h"
#include "sampling/independent_sampler.h"
#include "sampling/sampler_type.h"
#include "sampling/sobol_owen_sampler.h"

#include <concepts>
#include <cstdint>
#include <stdexcept>
#include <utility>

namespace tessera {

template <typename S>
concept PixelSampler = std::copyable<S> && std::constructible_from<S, const SamplerSetup&> &&
                       requires(S s, const S cs, glm::ivec2 pixel, uint64_t index, int dim) {
                         s.start_pixel_sample(pixel, index, dim);
                         s.start_pixel_sample(pixel, index);
                         { s.get1d() } -> std::same_as<float>;
                         { s.get2d() } -> std::same_as<glm::vec2>;
                         { cs.get_pixel2d() } -> std::same_as<glm::vec2>;
                       };

/// Every sampler class with_sampler() can hand out, from the table in
/// sampler_type.h: code instantiated per sampler (the path loop of each
/// variant) expands this list, so a new sampler cannot be dispatched without
/// being compiled.
#define TESSERA_SAMPLER_CLASS_(type, name, Class, X) X(Class)
#define TESSERA_FOR_EACH_SAMPLER(X) TESSERA_SAMPLER_TABLE(TESSERA_SAMPLER_CLASS_, X)

#define TESSERA_ASSERT_PIXEL_SAMPLER(S) static_assert(PixelSampler<S>);
TESSERA_FOR_EACH_SAMPLER(TESSERA_ASSERT_PIXEL_SAMPLER)
#undef TESSERA_ASSERT_PIXEL_SAMPLER

/// Builds the sampler `setup` names and returns fn(sampler) (sampler is an
/// lvalue; copy it per thread). fn must return the same type for every
/// sampler type, e.g. a generic lambda `[&](auto& sampler) { ... }`.
template <typename Fn>
decltype(auto) with_sampler(const SamplerSetup& setup, Fn&& fn) {
  switch (setup.type) {
#define TESSERA_SAMPLER_CASE_(type, name, Class) \
  case SamplerType::type: {                      \
    Class sampler(setup);                        \
    return std::forward<Fn>(fn)(sampler);        \
  }
    TESSERA_SAMPLER_TABLE(TESSERA_SAMPLER_CASE_)
#undef TESSERA_SAMPLER_CASE_
  }
  throw std::invalid_argument("with_sampler: invalid SamplerType");
}

}  // namespace tessera

#pragma once
/// Sampler vocabulary shared by the concrete samplers and the dispatcher in
/// sampler.h. It lives in its own header so halton_sampler.h and
/// independent_sampler.h can take a SamplerSetup without including sampler.h
/// (which includes them: that would be a cycle). Include "sampler.h" instead.
#include "core/named_values.h"

#include <cstdint>
#include <optional>
#include <string_view>

namespace tessera {

/// The samplers, the one list of them: X(enumerator, "name", class), in the
/// order tables, benchmarks and messages list them. SamplerType, kSamplers,
/// kAllSamplerTypes, parse_sampler_type(), sampler_type_name(), and in
/// sampler.h TESSERA_FOR_EACH_SAMPLER and with_sampler(), are all generated
/// from it. Arguments after X are passed on to every X(...) after the three.
/// The classes are only named here; sampler.h includes their headers.
#define TESSERA_SAMPLER_TABLE(X, ...)                                             \
  X(HaltonNone, "halton-none", HaltonNoneSampler __VA_OPT__(, ) __VA_ARGS__)       \
  X(HaltonPermute, "halton-permute", HaltonPermuteSampler __VA_OPT__(, ) __VA_ARGS__) \
  X(HaltonOwen, "halton-owen", HaltonOwenSampler __VA_OPT__(, ) __VA_ARGS__)       \
  X(SobolOwen, "sobol-owen", SobolOwenSampler __VA_OPT__(, ) __VA_ARGS__)          \
  X(Independent, "independent", IndependentSampler __VA_OPT__(, ) __VA_ARGS__)

#define TESSERA_SAMPLER_ENUMERATOR_(type, name, Class) type,
enum class SamplerType { TESSERA_SAMPLER_TABLE(TESSERA_SAMPLER_ENUMERATOR_) };
#undef TESSERA_SAMPLER_ENUMERATOR_

/// Every sampler type with its name.
#define TESSERA_SAMPLER_NAMED_(type, name, Class) {SamplerType::type, name},
inline constexpr NamedValue<SamplerType> kSamplers[] = {TESSERA_SAMPLER_TABLE(TESSERA_SAMPLER_NAMED_)};
#undef TESSERA_SAMPLER_NAMED_

/// Every sampler type, in the table's order.
#define TESSERA_SAMPLER_TYPE_(type, name, Class) SamplerType::type,
inline constexpr SamplerType kAllSamplerTypes[] = {TESSERA_SAMPLER_TABLE(TESSERA_SAMPLER_TYPE_)};
#undef TESSERA_SAMPLER_TYPE_

/// Everything a sampler needs to be built: all of its output is a pure
/// function of this plus (pixel, sample index, dimension).
struct SamplerSetup {
  SamplerType type = SamplerType::HaltonOwen;
  uint64_t seed = 0;
  int width = 1, height = 1;  // full film resolution (Halton sizes its pixel tiling from it)
};

/// Accepts exactly the names printed by sampler_type_name() (case-sensitive).
[[nodiscard]] constexpr std::optional<SamplerType> parse_sampler_type(std::string_view name) {
  return value_named(kSamplers, name);
}

[[nodiscard]] constexpr std::string_view sampler_type_name(SamplerType type) { return name_of(kSamplers, type); }

}  // namespace tessera

#pragma once
/// Sampler vocabulary shared by the concrete samplers and the dispatcher in
/// sampler.h. It lives in its own header so halton_sampler.h and
/// independent_sampler.h can take a SamplerSetup without including sampler.h
/// (which includes them: that would be a cycle). Include "sampler.h" instead.
#include <cstdint>
#include <optional>
#include <string_view>

namespace tessera {

enum class SamplerType { HaltonNone, HaltonPermute, HaltonOwen, Independent, SobolOwen };

/// Every sampler type, in the order tables and benchmarks list them.
inline constexpr SamplerType kAllSamplerTypes[] = {SamplerType::HaltonNone, SamplerType::HaltonPermute,
                                                   SamplerType::HaltonOwen, SamplerType::SobolOwen,
                                                   SamplerType::Independent};

/// Everything a sampler needs to be built: all of its output is a pure
/// function of this plus (pixel, sample index, dimension).
struct SamplerSetup {
  SamplerType type = SamplerType::HaltonOwen;
  uint64_t seed = 0;
  int width = 1, height = 1;  // full film resolution (Halton sizes its pixel tiling from it)
};

/// Accepts exactly the names printed by sampler_type_name() (case-sensitive).
[[nodiscard]] constexpr std::optional<SamplerType> parse_sampler_type(std::string_view name) {
  if (name == "halton-none") return SamplerType::HaltonNone;
  if (name == "halton-permute") return SamplerType::HaltonPermute;
  if (name == "halton-owen") return SamplerType::HaltonOwen;
  if (name == "independent") return SamplerType::Independent;
  if (name == "sobol-owen") return SamplerType::SobolOwen;
  return std::nullopt;
}

[[nodiscard]] constexpr std::string_view sampler_type_name(SamplerType type) {
  switch (type) {
    case SamplerType::HaltonNone: return "halton-none";
    case SamplerType::HaltonPermute: return "halton-permute";
    case SamplerType::HaltonOwen: return "halton-owen";
    case SamplerType::Independent: return "independent";
    case SamplerType::SobolOwen: return "sobol-owen";
  }
  return "unknown";
}

}  // namespace tessera

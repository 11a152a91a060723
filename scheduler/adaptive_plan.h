#pragma once
/// Adaptive sampling's next pass: how many more samples each pixel takes,
/// from the film alone (so the image is the same for any thread count, tile
/// size and tile order).
///  - Until it holds min_spp (rounded up to whole rounds of the X·Y strata),
///    a pixel takes what it lacks.
///  - Then its error is the largest pixel_relative_error() in its 3×3
///    neighbourhood: a pixel next to a noisy one keeps sampling, so the edge
///    of a noisy region (a caustic, a shadow's penumbra) is not cut off by a
///    neighbour whose few samples happened to agree.
///  - At most `threshold`: it stops. Otherwise it takes the samples its error
///    predicts it needs (error ∝ 1/√n: n·(e/t)² in all), in whole rounds, at
///    least one round and at most doubling what it holds (a noisy estimate
///    must not send it to the cap at once), never past the cap.
#include "render/adaptive_spec.h"
#include "render/film.h"

#include <cstdint>
#include <vector>

namespace tessera {

struct AdaptivePass {
  std::vector<uint32_t> counts;  ///< samples each pixel takes next, row-major
  uint64_t samples = 0;          ///< their sum
  size_t active = 0;             ///< pixels with a count above 0
  size_t converged = 0;          ///< pixels stopped by the threshold (the rest of the stopped are at the cap)
};

/// `round`: samples in one round of the strata; `cap`: samples per pixel no
/// pixel goes past (the spec's max_spp, or less).
[[nodiscard]] AdaptivePass plan_adaptive_pass(const Film& film, const AdaptiveSpec& spec, uint64_t round, uint64_t cap);

/// Scales a pass down to about `samples` in all (each count in proportion,
/// rounded down), for a budget that cannot pay for the whole pass.
void shrink_pass(AdaptivePass& pass, uint64_t samples);

}  // namespace tessera

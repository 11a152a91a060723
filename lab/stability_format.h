#pragma once
/// Number formatting for the stability table's figures.
#include <cstdint>
#include <string>

namespace tessera::stability {

/// 1e-4, 1e5, 0.5, 1000 … (a power of ten as 1eN, otherwise %g).
[[nodiscard]] std::string sci(double v);
/// 1,000,000
[[nodiscard]] std::string count(uint64_t v);
/// a ratio as a percentage with `digits` decimals: 0.0123 → "1.23%"
[[nodiscard]] std::string pct(double ratio, int digits = 2);
/// %.*g
[[nodiscard]] std::string num(double v, int digits = 4);

}  // namespace tessera::stability

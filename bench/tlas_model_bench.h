#pragma once
/// `tessera bench tlas-model`: measures the constants of the TLAS cost model
/// (accel.cpp) on synthetic instance boxes: ns per box of the linear list,
/// and the TLAS's fixed cost per ray and cost per node visit, fitted by least
/// squares over box counts against the model's predicted visits.
#include <nlohmann/json.hpp>

#include <string>

namespace tessera::bench {

[[nodiscard]] nlohmann::json run_tlas_model_bench(size_t rays, int runs);
[[nodiscard]] std::string tlas_model_table(const nlohmann::json& j);

}  // namespace tessera::bench

#pragma once
/// The parameters of the furnace tests (a closed box of albedo ρ rendered to
/// a fixed max_depth): the grid of cases, how gtest prints one, and readable
/// test names.
#include <gtest/gtest.h>

#include <cstdio>
#include <initializer_list>
#include <ostream>
#include <string>
#include <vector>

namespace tessera::test {

struct FurnaceCase {
  float albedo;
  int depth;
};

inline void PrintTo(const FurnaceCase& c, std::ostream* os) { *os << "albedo " << c.albedo << ", depth " << c.depth; }

/// Every albedo with every depth, albedo-major.
inline std::vector<FurnaceCase> furnace_cases(std::initializer_list<float> albedos, std::initializer_list<int> depths) {
  std::vector<FurnaceCase> v;
  for (float a : albedos)
    for (int d : depths) v.push_back({a, d});
  return v;
}

/// Test names such as "albedo_0_9_depth_5" (kDecimals = 1) or
/// "albedo_0_999_depth_1000" (kDecimals = 3).
template <int kDecimals>
std::string furnace_case_name(const ::testing::TestParamInfo<FurnaceCase>& info) {
  char albedo[32];
  std::snprintf(albedo, sizeof albedo, "%.*f", kDecimals, double(info.param.albedo));
  std::string a = albedo;
  for (char& c : a) c = c == '.' ? '_' : c;
  return "albedo_" + a + "_depth_" + std::to_string(info.param.depth);
}

}  // namespace tessera::test

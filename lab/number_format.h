#pragma once
/// Numbers as the studies' CSV columns write them.
#include <cstdio>
#include <string>

namespace tessera {

/// `v` as printf's %.6g.
[[nodiscard]] inline std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace tessera

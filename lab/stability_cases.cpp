#include "lab/stability_cases.h"

#include "lab/stability_format.h"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace tessera::stability {

std::string sci(double v) {
  if (v != 0.0 && std::isfinite(v)) {
    const double e = std::round(std::log10(std::abs(v)));
    if (std::abs(e) >= 3 && std::abs(v - std::copysign(std::pow(10.0, e), v)) <= 1e-6 * std::abs(v))
      return std::string(v < 0 ? "-" : "") + "1e" + std::to_string(int(e));
  }
  return num(v, 6);
}

std::string count(uint64_t v) {
  const std::string digits = std::to_string(v);
  std::string out;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string pct(double ratio, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f%%", digits, 100.0 * ratio);
  return buf;
}

std::string num(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::vector<Row> run_all(const std::string& scene_dir, bool slow) {
  std::vector<Row> rows;
  auto last = std::chrono::steady_clock::now();
  auto add = [&](const Row& r) {
    rows.push_back(r);
    const auto now = std::chrono::steady_clock::now();
    std::fprintf(stderr, "  %s %6.2f s  %s\n", r.pass ? "pass" : "FAIL",
                 std::chrono::duration<double>(now - last).count(), r.name.c_str());
    last = now;
  };
  for (float s : {1.0f, 1e-4f, 1e4f}) add(closed_mesh_rays(s, 1'000'000).row());
  add(shared_edge_rays(vec3(0.0f)).row());
  add(shared_edge_rays(vec3(1e4f, 1e4f, 0.0f)).row());

  CornellSettings cs;
  cs.scene_dir = scene_dir;
  const CornellBase base = cornell_base(cs);
  for (double f : {1e3, 1e4, 1e5}) add(translated_cornell(base, f).row());
  for (double f : {1e3, 1e4, 1e5}) add(translated_cornell(base, f, false).row());
  for (double f : {1e-4, 1e-3, 1e3, 1e4}) add(scaled_cornell(base, f).row());
  add(orthographic_cornell(cs).row());
  add(degenerate_cornell(base).row());
  add(camera_inside_mesh(cs).row());
  add(camera_far_away(cs).row());

  for (float a : {0.5f, 0.9f, 0.99f, 0.999f})
    for (int d : {0, 1, 10, 100, 1000}) add(furnace_fixed_depth(a, d).row());
  if (slow)
    for (float a : {0.5f, 0.9f, 0.99f, 0.999f}) add(furnace_roulette(a, 1000).row());
  add(tiny_light(cs).row());

  for (const LimitResult& l : depth_limits()) add(l.row());
  add(spp_on_one_pixel(20).row());
  add(sample_index_wrap().row());
  add(deep_dimensions().row());
  for (const LimitResult& l : image_sizes()) add(l.row());
  add(threads_over_tiles().row());
  if (slow) add(big_image(8192).row());
  return rows;
}

std::string markdown(const std::vector<Row>& rows) {
  auto cell = [](std::string s) {
    for (size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
    return s;
  };
  std::string out = "| case | check | figure | result |\n| --- | --- | --- | --- |\n";
  for (const Row& r : rows)
    out += "| " + cell(r.name) + " | " + cell(r.check) + " | " + cell(r.figure) + " | " + (r.pass ? "pass" : "**FAIL**") + " |\n";
  return out;
}

}  // namespace tessera::stability

#include "render/render_config.h"

#include <limits>
#include <thread>

namespace tessera {
namespace {

using nlohmann::json;

const char* const kKeys[] = {"width",  "height",     "spp",       "light_samples", "max_depth", "nee_at_max_depth",
                             "tlas",   "accel",   "threads",    "sampler",   "seed",          "tile_size", "tile_order",
                             "rr_depth", "clamp", "scene_index", "half_float", "time_limit_s", "target_relmse",
                             "max_spp", "reference", "render_path"};

std::string allowed_keys() {
  std::string s;
  for (const char* k : kKeys) s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}

[[noreturn]] void bad(const std::string& key, const json& v, const std::string& expected) {
  throw InputError(InputError::Kind::Invalid, "config." + key, "expected " + expected + ", got " + v.dump());
}

int get_int(const std::string& key, const json& v, int lo, int hi) {
  const std::string range = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (v.is_number_integer()) {
    if (v.is_number_unsigned()) {
      // nlohmann parses every non-negative integer as unsigned: the lower
      // bound applies here too (width 0 or tile_size 0 used to pass).
      const uint64_t u = v.get<uint64_t>();
      if (u > uint64_t(hi) || (lo > 0 && u < uint64_t(lo))) bad(key, v, range);
      return int(u);
    }
    const int64_t x = v.get<int64_t>();
    if (x < lo || x > hi) bad(key, v, range);
    return int(x);
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::isfinite(d) && d == std::floor(d) && d >= lo && d <= hi) return int(d);
  }
  bad(key, v, range);
}

std::array<int, 2> get_pair(const std::string& key, const json& v, int lo, int hi) {
  if (v.is_number()) return {get_int(key, v, lo, hi), 1};
  if (!v.is_array() || v.size() != 2) bad(key, v, "[X, Y] with integers in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return {get_int(key + "[0]", v[0], lo, hi), get_int(key + "[1]", v[1], lo, hi)};
}

double get_nonneg(const std::string& key, const json& v, const std::string& meaning) {
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.0)
    bad(key, v, "a finite number >= 0 (" + meaning + ")");
  return v.get<double>();
}

bool get_bool(const std::string& key, const json& v) {
  if (!v.is_boolean()) bad(key, v, "true or false");
  return v.get<bool>();
}

}  // namespace

std::string_view tlas_mode_name(TlasMode m) {
  switch (m) {
    case TlasMode::Off: return "off";
    case TlasMode::On: return "on";
    case TlasMode::Auto: return "auto";
  }
  return "?";
}

int RenderConfig::resolved_threads() const {
  if (threads > 0) return threads;
  return std::max(1, int(std::thread::hardware_concurrency()));
}

void RenderConfig::set(const std::string& key, const json& v) {
  if (key == "width") width = get_int(key, v, 1, 65536);
  else if (key == "height") height = get_int(key, v, 1, 65536);
  else if (key == "spp") {
    spp = get_pair(key, v, 1, 1 << 20);
    if (int64_t(spp[0]) * spp[1] > (1 << 24)) bad(key, v, "at most 2^24 samples per pixel in all");
  } else if (key == "light_samples") {
    light_samples = get_pair(key, v, 1, 64);
  } else if (key == "max_depth") max_depth = get_int(key, v, 0, 100000);
  else if (key == "nee_at_max_depth") nee_at_max_depth = get_bool(key, v);
  else if (key == "accel") {
    const auto a = v.is_string() ? parse_accel_type(v.get<std::string>()) : std::nullopt;
    if (!a) bad(key, v, "\"bvh2\", \"bvh4\" or \"bvh8\"");
    accel = *a;
  } else if (key == "tlas") {
    if (v == "off") tlas = TlasMode::Off;
    else if (v == "on") tlas = TlasMode::On;
    else if (v == "auto") tlas = TlasMode::Auto;
    else bad(key, v, "\"off\", \"on\" or \"auto\"");
  } else if (key == "threads") threads = get_int(key, v, 0, 1024);
  else if (key == "sampler") {
    const auto t = v.is_string() ? parse_sampler_type(v.get<std::string>()) : std::nullopt;
    if (!t) bad(key, v, quoted_choices(kSamplers));
    sampler = *t;
  } else if (key == "seed") {
    if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<int64_t>() < 0)) bad(key, v, "a non-negative integer");
    seed = v.get<uint64_t>();
  } else if (key == "tile_size") tile_size = get_int(key, v, 1, 4096);
  else if (key == "tile_order") {
    const auto o = v.is_string() ? parse_tile_order(v.get<std::string>()) : std::nullopt;
    if (!o) bad(key, v, quoted_choices(kTileOrders));
    tile_order = *o;
  } else if (key == "rr_depth") rr_depth = get_int(key, v, 0, 100000);
  else if (key == "clamp") {
    // Stored as float: a double above FLT_MAX would become inf (and null in the stats JSON).
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.0 ||
        v.get<double>() > double(std::numeric_limits<float>::max()))
      bad(key, v, "a finite number >= 0 (0 = off)");
    clamp = v.get<float>();
  } else if (key == "scene_index") scene_index = get_int(key, v, -1, 1 << 20);
  else if (key == "half_float") half_float = get_bool(key, v);
  else if (key == "time_limit_s") time_limit_s = get_nonneg(key, v, "seconds, 0 = off");
  else if (key == "target_relmse") target_relmse = get_nonneg(key, v, "0 = off");
  else if (key == "max_spp") max_spp = uint64_t(get_int(key, v, 0, 1 << 24));
  else if (key == "reference") {
    if (!v.is_string()) bad(key, v, "a file name inside the scene's folder, or \"\" for none");
    reference = v.get<std::string>();
  } else if (key == "render_path") {
    std::string names = "\"auto\"";
    for (const RenderVariant& p : kRenderVariants) names += std::string(", \"") + p.name + "\"";
    if (!v.is_string()) bad(key, v, names);
    const std::string s = v.get<std::string>();
    bool known = s == "auto";
    for (const RenderVariant& p : kRenderVariants) known = known || s == p.name;
    if (!known) bad(key, v, names);
    render_path = s;
  } else
    throw InputError(InputError::Kind::Invalid, "config." + key, "unknown key (allowed: " + allowed_keys() + ")");
}

RenderConfig RenderConfig::from_json(const json& j, const RenderConfig& base) {
  if (!j.is_object()) throw InputError(InputError::Kind::Invalid, "config", "expected a JSON object, got " + std::string(j.type_name()));
  RenderConfig c = base;
  for (const auto& [k, v] : j.items()) c.set(k, v);
  return c;
}

json RenderConfig::to_json() const {
  return json{{"width", width},
              {"height", height},
              {"spp", {spp[0], spp[1]}},
              {"light_samples", {light_samples[0], light_samples[1]}},
              {"max_depth", max_depth},
              {"nee_at_max_depth", nee_at_max_depth},
              {"tlas", tlas_mode_name(tlas)},
              {"accel", accel_type_name(accel)},
              {"threads", threads},
              {"sampler", sampler_type_name(sampler)},
              {"seed", seed},
              {"tile_size", tile_size},
              {"tile_order", tile_order_name(tile_order)},
              {"rr_depth", rr_depth},
              {"clamp", clamp},
              {"scene_index", scene_index},
              {"half_float", half_float},
              {"time_limit_s", time_limit_s},
              {"target_relmse", target_relmse},
              {"max_spp", max_spp},
              {"reference", reference},
              {"render_path", render_path}};
}

}  // namespace tessera

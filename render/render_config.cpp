#include "render/render_config.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <thread>

namespace tessera {
namespace {

using nlohmann::json;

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

constexpr NamedValue<TlasMode> kTlasModes[] = {{TlasMode::Off, "off"}, {TlasMode::On, "on"}, {TlasMode::Auto, "auto"}};

/// How one key's JSON value becomes a member of type T (validated; throws
/// through bad() naming the key as given) and how the member is written back.
template <typename T>
struct Format {
  std::function<T(const std::string& key, const json& v)> parse;
  std::function<json(const T&)> write = [](const T& x) { return json(x); };
};

Format<int> integer(int lo, int hi) {
  return {[lo, hi](const std::string& k, const json& v) { return get_int(k, v, lo, hi); }};
}

Format<std::array<int, 2>> int_pair(int lo, int hi) {
  return {[lo, hi](const std::string& k, const json& v) { return get_pair(k, v, lo, hi); }};
}

Format<bool> boolean() { return {get_bool}; }

Format<double> nonneg(const std::string& meaning) {
  return {[meaning](const std::string& k, const json& v) { return get_nonneg(k, v, meaning); }};
}

/// One of a table's names.
template <typename E, size_t N>
Format<E> one_of(const NamedValue<E> (&table)[N]) {
  return {[&table](const std::string& k, const json& v) {
            const auto e = v.is_string() ? value_named(table, v.get<std::string>()) : std::nullopt;
            if (!e) bad(k, v, quoted_choices(table));
            return *e;
          },
          [&table](const E& e) { return json(name_of(table, e)); }};
}

Format<std::array<int, 2>> samples_per_pixel() {
  return {[](const std::string& k, const json& v) {
    const std::array<int, 2> spp = get_pair(k, v, 1, 1 << 20);
    if (int64_t(spp[0]) * spp[1] > (1 << 24)) bad(k, v, "at most 2^24 samples per pixel in all");
    return spp;
  }};
}

Format<AccelType> accel_type() {
  return {[](const std::string& k, const json& v) {
            const auto a = v.is_string() ? parse_accel_type(v.get<std::string>()) : std::nullopt;
            if (!a) bad(k, v, "\"bvh2\", \"bvh4\" or \"bvh8\"");
            return *a;
          },
          [](const AccelType& a) { return json(accel_type_name(a)); }};
}

Format<uint64_t> seed() {
  return {[](const std::string& k, const json& v) {
    if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<int64_t>() < 0)) bad(k, v, "a non-negative integer");
    return v.get<uint64_t>();
  }};
}

Format<float> clamp_value() {
  return {[](const std::string& k, const json& v) {
    // Stored as float: a double above FLT_MAX would become inf (and null in the stats JSON).
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.0 ||
        v.get<double>() > double(std::numeric_limits<float>::max()))
      bad(k, v, "a finite number >= 0 (0 = off)");
    return v.get<float>();
  }};
}

Format<uint64_t> max_spp() {
  return {[](const std::string& k, const json& v) { return uint64_t(get_int(k, v, 0, 1 << 24)); }};
}

Format<std::string> file_name() {
  return {[](const std::string& k, const json& v) {
    if (!v.is_string()) bad(k, v, "a file name inside the scene's folder, or \"\" for none");
    return v.get<std::string>();
  }};
}

/// "auto" or a name from kRenderVariants.
Format<std::string> variant_name() {
  return {[](const std::string& k, const json& v) {
    std::vector<std::string_view> names{"auto"};
    for (const RenderVariant& p : kRenderVariants) names.push_back(p.name);
    const std::string s = v.is_string() ? v.get<std::string>() : std::string();
    if (!v.is_string() || std::find(names.begin(), names.end(), s) == names.end()) bad(k, v, quoted_choices(names));
    return s;
  }};
}

Format<CameraSpec> camera_spec() {
  return {[](const std::string& k, const json& v) { return parse_camera_spec(v, "config." + k); },
          [](const CameraSpec& s) { return camera_spec_to_json(s); }};
}

Format<EnvironmentSpec> environment_spec() {
  return {[](const std::string& k, const json& v) { return parse_environment_spec(v, "config." + k); },
          [](const EnvironmentSpec& s) { return environment_spec_to_json(s); }};
}

Format<AdaptiveSpec> adaptive_spec() {
  return {[](const std::string& k, const json& v) { return parse_adaptive_spec(v, "config." + k); },
          [](const AdaptiveSpec& a) { return adaptive_spec_to_json(a); }};
}

/// A list of names from kAovs, each at most once.
Format<AovSet> aov_set() {
  return {[](const std::string& k, const json& v) {
            std::vector<std::string_view> names;
            for (const AovInfo& i : kAovs) names.push_back(i.name);
            const std::string expected = "a list of " + quoted_choices(names);
            if (!v.is_array()) bad(k, v, expected);
            AovSet set = 0;
            for (size_t i = 0; i < v.size(); ++i) {
              const std::string ki = k + "[" + std::to_string(i) + "]";
              const auto a = v[i].is_string() ? parse_aov(v[i].get<std::string>()) : std::nullopt;
              if (!a) bad(ki, v[i], quoted_choices(names));
              if (set & aov_bit(*a)) bad(ki, v[i], "each AOV once");
              set |= aov_bit(*a);
            }
            return set;
          },
          [](const AovSet& set) {
            json j = json::array();
            for (const AovInfo& i : kAovs)
              if (set & aov_bit(i.aov)) j.push_back(i.name);
            return j;
          }};
}

/// One config key: how set() parses it into the config and how to_json()
/// writes it. An old name (alias_of set) parses as the key it stands for,
/// with errors naming the old name, and is not written.
struct Key {
  std::string_view name;
  std::function<void(RenderConfig&, const std::string& key, const json& v)> parse;
  std::function<json(const RenderConfig&)> write;
  std::string_view alias_of;
};

template <typename T>
Key key(std::string_view name, T RenderConfig::*member, Format<T> f) {
  return {name, [member, parse = f.parse](RenderConfig& c, const std::string& k, const json& v) { c.*member = parse(k, v); },
          [member, write = f.write](const RenderConfig& c) { return write(c.*member); }, {}};
}

Key old_name(std::string_view name, std::string_view of) { return {name, {}, {}, of}; }

/// The keys, in the order the allowed-keys message lists them.
const std::vector<Key>& config_keys() {
  using C = RenderConfig;
  static const std::vector<Key> keys = {
      key("width", &C::width, integer(1, 65536)),
      key("height", &C::height, integer(1, 65536)),
      key("spp", &C::spp, samples_per_pixel()),
      key("light_samples", &C::light_samples, int_pair(1, 64)),
      key("max_depth", &C::max_depth, integer(0, 100000)),
      key("nee_at_max_depth", &C::nee_at_max_depth, boolean()),
      key("tlas", &C::tlas, one_of(kTlasModes)),
      key("accel", &C::accel, accel_type()),
      key("threads", &C::threads, integer(0, 1024)),
      key("sampler", &C::sampler, one_of(kSamplers)),
      key("seed", &C::seed, seed()),
      key("tile_size", &C::tile_size, integer(1, 4096)),
      key("tile_order", &C::tile_order, one_of(kTileOrders)),
      key("rr_depth", &C::rr_depth, integer(0, 100000)),
      key("clamp", &C::clamp, clamp_value()),
      key("scene_index", &C::scene_index, integer(-1, 1 << 20)),
      key("half_float", &C::half_float, boolean()),
      key("time_limit_s", &C::time_limit_s, nonneg("seconds, 0 = off")),
      key("target_relmse", &C::target_relmse, nonneg("0 = off")),
      key("max_spp", &C::max_spp, max_spp()),
      key("adaptive", &C::adaptive, adaptive_spec()),
      key("reference", &C::reference, file_name()),
      key("variant", &C::variant, variant_name()),
      key("camera", &C::camera, camera_spec()),
      key("environment", &C::environment, environment_spec()),
      key("aovs", &C::aovs, aov_set()),
      old_name("render_path", "variant"),  // accepted for one release
  };
  return keys;
}

const Key* find_key(std::string_view name) {
  const std::vector<Key>& keys = config_keys();
  const auto it = std::find_if(keys.begin(), keys.end(), [&](const Key& k) { return k.name == name; });
  return it == keys.end() ? nullptr : &*it;
}

std::string allowed_keys() {
  std::string s;
  for (const Key& k : config_keys()) s += (s.empty() ? "" : ", ") + std::string(k.name);
  return s;
}

}  // namespace

std::string_view tlas_mode_name(TlasMode m) { return name_of(kTlasModes, m); }

int RenderConfig::resolved_threads() const {
  if (threads > 0) return threads;
  return std::max(1, int(std::thread::hardware_concurrency()));
}

void RenderConfig::set(const std::string& key, const json& v) {
  const Key* k = find_key(key);
  if (!k) throw InputError(InputError::Kind::Invalid, "config." + key, "unknown key (allowed: " + allowed_keys() + ")");
  if (!k->alias_of.empty()) k = find_key(k->alias_of);
  k->parse(*this, key, v);
}

RenderConfig RenderConfig::from_json(const json& j, const RenderConfig& base) {
  if (!j.is_object()) throw InputError(InputError::Kind::Invalid, "config", "expected a JSON object, got " + std::string(j.type_name()));
  RenderConfig c = base;
  for (const auto& [k, v] : j.items()) c.set(k, v);
  return c;
}

json RenderConfig::to_json() const {
  json j = json::object();
  for (const Key& k : config_keys())
    if (k.alias_of.empty()) j[std::string(k.name)] = k.write(*this);
  return j;
}

std::vector<std::string_view> RenderConfig::keys() {
  std::vector<std::string_view> names;
  for (const Key& k : config_keys()) names.push_back(k.name);
  return names;
}

}  // namespace tessera

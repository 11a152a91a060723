#include "server/scene_source.h"

#include "server/content_hash.h"

#include "server/api_error.h"
#include "server/base64.h"
#include "io/gltf_loader.h"

#include <algorithm>
#include <chrono>
#include <cstring>

namespace tessera::server {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::span<const uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

/// A GLB's JSON chunk, for the depth check before tinygltf reads it; the
/// container itself is validated by tinygltf (lengths, alignment, chunk types).
std::string_view glb_json_chunk(const std::vector<uint8_t>& b) {
  if (b.size() < 20 || std::memcmp(b.data(), "glTF", 4) != 0) return {};
  uint32_t len = 0;
  std::memcpy(&len, b.data() + 12, 4);
  const size_t n = std::min<size_t>(len, b.size() - 20);
  return {reinterpret_cast<const char*>(b.data() + 20), n};
}

Scene load_or_throw(const std::function<Scene()>& load, const std::string& field) {
  try {
    return load();
  } catch (const InputError& e) {
    ApiError a = to_api_error(e);
    throw ApiError(a.status(), a.code(), a.what(), e.field().empty() ? field : e.field());
  }
}

}  // namespace

SceneLibrary::SceneLibrary(fs::path dir) : dir_(std::move(dir)) {}

bool SceneLibrary::valid_name(const std::string& name) {
  if (name.empty() || name.size() > 128 || name[0] == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.';
  });
}

std::vector<SceneEntry> SceneLibrary::list() const {
  std::vector<SceneEntry> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    const std::string ext = p.extension().string();
    if (ext != ".gltf" && ext != ".glb") continue;
    std::error_code ec2;
    if (!it->is_regular_file(ec2)) continue;
    SceneEntry e;
    e.name = p.stem().string();
    if (!valid_name(e.name)) continue;
    e.file = p.filename().string();
    e.bytes = uint64_t(it->file_size(ec2));
    out.push_back(std::move(e));
  }
  std::sort(out.begin(), out.end(), [](const SceneEntry& a, const SceneEntry& b) { return a.file < b.file; });
  return out;
}

LoadedScene SceneLibrary::load(const Json& spec, int scene_index) {
  if (!spec.is_object())
    throw ApiError(422, "invalid", "scene: expected an object {\"name\"}, {\"gltf\"} or {\"glb_base64\"}, got " + type_name(spec), "scene");
  if (spec.size() != 1)
    throw ApiError(422, "invalid", "scene: expected exactly one of \"name\", \"gltf\", \"glb_base64\"", "scene");
  const auto only = spec.begin();  // an iterator held in a local: items() proxies are temporaries
  const std::string key = only.key();
  const Json& value = only.value();
  LoadOptions lo;
  lo.scene_index = scene_index;
  if (key == "name") {
    if (!value.is_string()) throw ApiError(422, "invalid", "scene.name: expected a string, got " + type_name(value), "scene.name");
    return load_named(value.get<std::string>(), scene_index);
  }
  const auto t0 = Clock::now();
  LoadedScene out;
  if (key == "gltf") {
    if (!value.is_object()) throw ApiError(422, "invalid", "scene.gltf: expected a glTF JSON object, got " + type_name(value), "scene.gltf");
    const std::string text = value.dump();
    out.label = "inline glTF";
    const CacheKey ck{"gltf:" + sha256_hex(text), scene_index};
    if ((out.scene = cached(ck, {}, 0))) return out;
    out.scene = std::make_shared<const Scene>(load_or_throw([&] { return load_gltf_memory(as_bytes(text), "scene.gltf", lo); }, "scene.gltf"));
    remember(ck, {}, 0, out.scene);
  } else if (key == "glb_base64") {
    if (!value.is_string()) throw ApiError(422, "invalid", "scene.glb_base64: expected a base64 string, got " + type_name(value), "scene.glb_base64");
    const std::string& text = value.get_ref<const std::string&>();
    out.label = "inline GLB";
    const CacheKey ck{"glb:" + sha256_hex(text), scene_index};
    if ((out.scene = cached(ck, {}, 0))) return out;
    auto bytes = base64_decode(text);
    if (!bytes) throw ApiError(400, "malformed", "scene.glb_base64: not valid base64", "scene.glb_base64");
    if (bytes->size() < 4 || std::memcmp(bytes->data(), "glTF", 4) != 0)
      throw ApiError(400, "malformed", "scene.glb_base64: not a GLB (the magic 'glTF' is missing)", "scene.glb_base64");
    check_json_depth(glb_json_chunk(*bytes), "scene.glb_base64");
    out.scene = std::make_shared<const Scene>(load_or_throw([&] { return load_gltf_memory(*bytes, "scene.glb_base64", lo); }, "scene.glb_base64"));
    remember(ck, {}, 0, out.scene);
  } else {
    throw ApiError(422, "invalid", "scene." + key + ": unknown key (expected \"name\", \"gltf\" or \"glb_base64\")", "scene." + key);
  }
  out.load_seconds = seconds_since(t0);
  return out;
}

std::shared_ptr<const Scene> SceneLibrary::cached(const CacheKey& key, fs::file_time_type mtime, uint64_t size) {
  std::lock_guard lock(mu_);
  auto it = cache_.find(key);
  if (it == cache_.end() || it->second.mtime != mtime || it->second.size != size) return nullptr;
  it->second.last_use = ++use_clock_;
  return it->second.scene;
}

void SceneLibrary::remember(const CacheKey& key, fs::file_time_type mtime, uint64_t size, std::shared_ptr<const Scene> scene) {
  std::lock_guard lock(mu_);
  if (cache_.size() >= kCacheEntries && !cache_.count(key)) {
    auto oldest = std::min_element(cache_.begin(), cache_.end(),
                                   [](const auto& a, const auto& b) { return a.second.last_use < b.second.last_use; });
    cache_.erase(oldest);
  }
  cache_[key] = Cached{mtime, size, std::move(scene), ++use_clock_};
}

LoadedScene SceneLibrary::load_named(const std::string& name, int scene_index) {
  if (!valid_name(name) || name.find("..") != std::string::npos)
    throw ApiError(422, "invalid", "scene.name: '" + name + "' is not a scene name (letters, digits, '.', '-', '_'; see GET /v1/scenes)", "scene.name");
  std::error_code ec;
  fs::path path = dir_ / (name + ".gltf");
  if (!fs::is_regular_file(path, ec)) path = dir_ / (name + ".glb");
  if (!fs::is_regular_file(path, ec)) throw ApiError(404, "not_found", "scene.name: no scene '" + name + "' (see GET /v1/scenes)", "scene.name");
  // A link in the folder must not lead out of it.
  const fs::path root = fs::weakly_canonical(dir_, ec);
  const fs::path real = fs::canonical(path, ec);
  const fs::path rel = real.lexically_relative(root);
  if (ec || rel.empty() || *rel.begin() == "..")
    throw ApiError(403, "forbidden", "scene.name: '" + name + "' lies outside the scene folder", "scene.name");
  const auto mtime = fs::last_write_time(real, ec);
  const uint64_t size = fs::file_size(real, ec);
  const CacheKey key{"name:" + name, scene_index};
  if (auto scene = cached(key, mtime, size)) return {scene, name, 0.0, root};
  // Loaded outside the lock: two first requests may both load; both results are equal.
  const auto t0 = Clock::now();
  LoadOptions lo;
  lo.scene_index = scene_index;
  auto scene = std::make_shared<const Scene>(load_or_throw([&] { return load_gltf_file(path, lo); }, "scene.name"));
  const double load_seconds = seconds_since(t0);
  remember(key, mtime, size, scene);
  return {scene, name, load_seconds, root};
}

}  // namespace tessera::server

#include "server/scene_source.h"

#include "server/content_hash.h"

#include "server/api_error.h"
#include "server/base64.h"
#include "io/gltf_loader.h"
#include "io/scene_budget.h"

#include <algorithm>
#include <chrono>
#include <cstring>

namespace tessera::server {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// A GLB's JSON chunk, for the depth check before tinygltf reads it; the
/// container itself is validated by tinygltf (lengths, alignment, chunk types).
std::string_view glb_json_chunk(const std::vector<uint8_t>& b) {
  if (b.size() < 20 || std::memcmp(b.data(), "glTF", 4) != 0) return {};
  uint32_t len = 0;
  std::memcpy(&len, b.data() + 12, 4);
  const size_t n = std::min<size_t>(len, b.size() - 20);
  return {reinterpret_cast<const char*>(b.data() + 20), n};
}

/// An InputError of the loader as the API's error, named `field` when it names none.
ApiError api_error(const InputError& e, const std::string& field) {
  ApiError a = to_api_error(e);
  std::string msg = a.what();
  if (dynamic_cast<const OverBudgetError*>(&e))
    msg += " (a request's scene may use what its film leaves of half of --max-memory)";
  return ApiError(a.status(), a.code(), msg, e.field().empty() ? field : e.field());
}

/// Bytes a loaded scene's arrays hold (meshes, instances, textures): what the
/// cache counts against its limit.
uint64_t scene_memory_bytes(const Scene& s) {
  auto bytes = [](const auto& v) { return uint64_t(v.capacity()) * sizeof(v[0]); };
  uint64_t n = bytes(s.meshes) + bytes(s.instances) + bytes(s.materials) + s.texture_bytes();
  for (const Mesh& m : s.meshes)
    n += bytes(m.positions) + bytes(m.triangles) + bytes(m.triangle_material) + bytes(m.normals) + bytes(m.tangents) +
         bytes(m.uv[0]) + bytes(m.uv[1]) + bytes(m.colors);
  return n;
}

template <typename F>
auto loader_call(F&& f, const std::string& field) {
  try {
    return f();
  } catch (const InputError& e) {
    throw api_error(e, field);
  }
}

[[noreturn]] void over_budget(const std::string& field, const std::string& label, uint64_t bytes, uint64_t max_bytes) {
  throw ApiError(422, "over_budget",
                 field + ": scene '" + label + "' needs " + std::to_string(bytes) + " bytes as loaded, over the " +
                     std::to_string(max_bytes) + " bytes its film leaves of the request's share (half of --max-memory)",
                 field);
}

}  // namespace

SceneLibrary::SceneLibrary(fs::path dir, uint64_t cache_bytes) : dir_(std::move(dir)), cache_bytes_(cache_bytes) {}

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

SceneLibrary::Source SceneLibrary::resolve(const Json& spec, int scene_index) const {
  if (!spec.is_object())
    throw ApiError(422, "invalid", "scene: expected an object {\"name\"}, {\"gltf\"} or {\"glb_base64\"}, got " + type_name(spec), "scene");
  if (spec.size() != 1)
    throw ApiError(422, "invalid", "scene: expected exactly one of \"name\", \"gltf\", \"glb_base64\"", "scene");
  const auto only = spec.begin();  // an iterator held in a local: items() proxies are temporaries
  const std::string key = only.key();
  const Json& value = only.value();
  if (key == "name") {
    if (!value.is_string()) throw ApiError(422, "invalid", "scene.name: expected a string, got " + type_name(value), "scene.name");
    return resolve_named(value.get<std::string>(), scene_index);
  }
  Source src;
  if (key == "gltf") {
    if (!value.is_object()) throw ApiError(422, "invalid", "scene.gltf: expected a glTF JSON object, got " + type_name(value), "scene.gltf");
    const std::string text = value.dump();
    src.label = "inline glTF";
    src.field = "scene.gltf";
    src.key = {"gltf:" + sha256_hex(text), scene_index};
    src.bytes.assign(text.begin(), text.end());
  } else if (key == "glb_base64") {
    if (!value.is_string()) throw ApiError(422, "invalid", "scene.glb_base64: expected a base64 string, got " + type_name(value), "scene.glb_base64");
    const std::string& text = value.get_ref<const std::string&>();
    src.label = "inline GLB";
    src.field = "scene.glb_base64";
    src.key = {"glb:" + sha256_hex(text), scene_index};
    auto bytes = base64_decode(text);
    if (!bytes) throw ApiError(400, "malformed", "scene.glb_base64: not valid base64", "scene.glb_base64");
    if (bytes->size() < 4 || std::memcmp(bytes->data(), "glTF", 4) != 0)
      throw ApiError(400, "malformed", "scene.glb_base64: not a GLB (the magic 'glTF' is missing)", "scene.glb_base64");
    check_json_depth(glb_json_chunk(*bytes), "scene.glb_base64");
    src.bytes = std::move(*bytes);
  } else {
    throw ApiError(422, "invalid", "scene." + key + ": unknown key (expected \"name\", \"gltf\" or \"glb_base64\")", "scene." + key);
  }
  return src;
}

LoadedScene SceneLibrary::load(const Json& spec, int scene_index, uint64_t max_bytes) {
  Source src = resolve(spec, scene_index);
  LoadedScene out{nullptr, src.label, 0.0, src.folder};
  if ((out.scene = cached(src))) {
    if (const uint64_t bytes = scene_memory_bytes(*out.scene); bytes > max_bytes) over_budget(src.field, src.label, bytes, max_bytes);
    return out;
  }
  // Loaded outside the lock: two first requests may both load; both results are equal.
  const auto t0 = Clock::now();
  LoadOptions lo;
  lo.scene_index = scene_index;
  lo.max_scene_bytes = max_bytes;
  out.scene = std::make_shared<const Scene>(loader_call(
      [&] { return src.path.empty() ? load_gltf_memory(src.bytes, src.field, lo) : load_gltf_file(src.path, lo); },
      src.field));
  out.load_seconds = seconds_since(t0);
  remember(src, out.scene);
  return out;
}

SceneCheck SceneLibrary::check(const Json& spec, int scene_index, uint64_t max_bytes) {
  Source src = resolve(spec, scene_index);
  SceneCheck out{src.label, src.folder, 0};
  if (auto scene = cached(src)) {
    out.bytes = scene_memory_bytes(*scene);
  } else {
    bool known = false;
    {
      std::lock_guard lock(mu_);
      if (auto it = checked_.find(src.key); it != checked_.end() && it->second.mtime == src.mtime && it->second.size == src.size) {
        out.bytes = it->second.bytes;
        known = true;
      }
    }
    if (!known) {
      LoadOptions lo;
      lo.scene_index = scene_index;
      lo.max_scene_bytes = max_bytes;
      out.bytes = loader_call(
          [&] { return src.path.empty() ? check_gltf_memory(src.bytes, src.field, lo) : check_gltf_file(src.path, lo); },
          src.field).bytes;
      std::lock_guard lock(mu_);
      if (checked_.size() >= kCheckedEntries) checked_.clear();  // small entries: forgetting them all is cheap
      checked_[src.key] = Checked{src.mtime, src.size, out.bytes};
    }
  }
  if (out.bytes > max_bytes) over_budget(src.field, src.label, out.bytes, max_bytes);
  return out;
}

std::shared_ptr<const Scene> SceneLibrary::cached(const Source& src) {
  std::lock_guard lock(mu_);
  auto it = cache_.find(src.key);
  if (it == cache_.end() || it->second.mtime != src.mtime || it->second.size != src.size) return nullptr;
  it->second.last_use = ++use_clock_;
  return it->second.scene;
}

void SceneLibrary::remember(const Source& src, std::shared_ptr<const Scene> scene) {
  const uint64_t bytes = scene_memory_bytes(*scene);
  std::lock_guard lock(mu_);
  if (auto it = cache_.find(src.key); it != cache_.end()) {
    cached_bytes_ -= it->second.bytes;
    cache_.erase(it);
  }
  if (bytes > cache_bytes_) return;  // larger than the cache: loaded for each job
  while (!cache_.empty() && (cache_.size() >= kCacheEntries || cached_bytes_ + bytes > cache_bytes_)) {
    auto oldest = std::min_element(cache_.begin(), cache_.end(),
                                   [](const auto& a, const auto& b) { return a.second.last_use < b.second.last_use; });
    cached_bytes_ -= oldest->second.bytes;
    cache_.erase(oldest);
  }
  cache_[src.key] = Cached{src.mtime, src.size, std::move(scene), bytes, ++use_clock_};
  cached_bytes_ += bytes;
}

SceneLibrary::Source SceneLibrary::resolve_named(const std::string& name, int scene_index) const {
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
  Source src;
  src.key = {"name:" + name, scene_index};
  src.mtime = fs::last_write_time(real, ec);
  src.size = fs::file_size(real, ec);
  src.label = name;
  src.field = "scene.name";
  src.folder = root;
  src.path = path;
  return src;
}

}  // namespace tessera::server

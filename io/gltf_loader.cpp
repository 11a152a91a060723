#include "io/gltf_loader.h"

#include "core/input_file.h"
#include "core/strict_json.h"
#include "io/gltf_image_uris.h"
#include "io/gltf_to_scene.h"

#include <tiny_gltf.h>

#include <fstream>
#include <limits>
#include <set>
#include <system_error>

namespace tessera {
namespace fs = std::filesystem;
namespace {

/// What the confined filesystem callbacks may touch.
struct FsSandbox {
  bool allow_files = false;
  fs::path root;  ///< canonical folder; files must lie strictly inside it
  uint64_t max_bytes = 0;
  std::string refused;  ///< first refused path, for the error message
  /// External image files: tinygltf is told they do not exist, so it never
  /// reads them; the converter reads the ones a used material needs.
  std::set<fs::path> deferred;
};

bool inside_root(const FsSandbox& box, const std::string& path, fs::path& resolved) {
  if (!box.allow_files) return false;
  std::error_code ec;
  resolved = fs::weakly_canonical(fs::path(path), ec);
  if (ec) return false;
  const auto rel = resolved.lexically_relative(box.root);
  if (rel.empty() || rel.is_absolute()) return false;
  const auto first = *rel.begin();
  return first != ".." && first != ".";
}

bool fs_exists(const std::string& path, void* user) {
  auto* box = static_cast<FsSandbox*>(user);
  fs::path resolved;
  std::error_code ec;
  // After the scene's folder tinygltf also tries the URI relative to the
  // working directory ("./uri"); for a file scene (absolute folder) that
  // candidate is never allowed and is not the URI's fault.
  if (box->allow_files && fs::path(path).is_relative()) return false;
  {
    const fs::path canon = fs::weakly_canonical(fs::path(path.rfind("./", 0) == 0 ? path.substr(2) : path), ec);
    if (!ec && box->deferred.count(canon)) return false;  // an image: see load_model
  }
  // tinygltf asks FileExists before ReadWholeFile and reports a plain "File
  // not found" when told no: record the refusal here, or the error would
  // hide that the URI was forbidden rather than missing.
  if (!inside_root(*box, path, resolved)) {
    if (box->refused.empty()) box->refused = path;
    return false;
  }
  // Images the converter reads lazily are hidden from tinygltf.
  return !box->deferred.count(resolved) && fs::is_regular_file(resolved, ec);
}

std::string fs_expand(const std::string& path, void*) { return path; }  // no ~ or $VAR expansion

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto* box = static_cast<FsSandbox*>(user);
  fs::path resolved;
  {
    std::error_code ec;
    const fs::path canon = fs::weakly_canonical(fs::path(path.rfind("./", 0) == 0 ? path.substr(2) : path), ec);
    if (!ec && box->deferred.count(canon)) {  // an image: the converter decides (see load_model)
      if (err) *err += "image '" + path + "' is read by the converter\n";
      return false;
    }
  }
  if (!inside_root(*box, path, resolved)) {
    if (box->refused.empty()) box->refused = path;
    if (err) *err += "refused to read '" + path + "': outside the scene's folder or not allowed\n";
    return false;
  }
  std::error_code ec;
  const auto size = fs::file_size(resolved, ec);
  if (ec || !fs::is_regular_file(resolved, ec)) {
    if (err) *err += "cannot read '" + path + "'\n";
    return false;
  }
  if (size > box->max_bytes) {
    if (err) *err += "'" + path + "' is larger than the limit of " + std::to_string(box->max_bytes) + " bytes\n";
    return false;
  }
  std::ifstream f(resolved, std::ios::binary);
  out->resize(size);
  if (size > 0 && !f.read(reinterpret_cast<char*>(out->data()), std::streamsize(size))) {
    if (err) *err += "cannot read '" + path + "'\n";
    return false;
  }
  return true;
}

/// Reads `path` (already resolved) within the size limit; "" on success.
std::string read_file(const fs::path& path, uint64_t max_bytes, std::vector<uint8_t>& out) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return "no such file";
  const auto size = fs::file_size(path, ec);
  if (ec) return "cannot read it";
  if (size > max_bytes) return "larger than the limit of " + std::to_string(max_bytes) + " bytes";
  std::ifstream f(path, std::ios::binary);
  out.resize(size);
  if (size > 0 && !f.read(reinterpret_cast<char*>(out.data()), std::streamsize(size))) return "cannot read it";
  return {};
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing files is not allowed\n";
  return false;
}

/// Images are not decoded while parsing. A data: URI's bytes are kept as
/// they are; image files are not even read (FsSandbox::deferred); images in
/// buffer views stay in their buffer. The converter decodes only the images
/// that the rendered scene's materials use.
bool keep_encoded_image(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
  if (image->bufferView >= 0) return true;
  image->as_is = true;
  if (bytes && size > 0) image->image.assign(bytes, bytes + size);
  return true;
}

bool is_glb(std::span<const uint8_t> bytes) {
  return bytes.size() >= 4 && bytes[0] == 'g' && bytes[1] == 'l' && bytes[2] == 'T' && bytes[3] == 'F';
}

uint32_t le32(const uint8_t* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }

/// The JSON a glTF or GLB holds; empty when a GLB's header is broken (tinygltf says how).
std::string_view gltf_json(std::span<const uint8_t> bytes) {
  const auto* text = reinterpret_cast<const char*>(bytes.data());
  if (!is_glb(bytes)) return {text, bytes.size()};
  // 12-byte header, then the first chunk: length, type "JSON", data.
  if (bytes.size() < 20 || le32(bytes.data() + 16) != 0x4E4F534Au) return {};
  const uint32_t length = le32(bytes.data() + 12);
  if (length > bytes.size() - 20) return {};
  return {text + 20, length};
}

/// tinygltf's JSON parser keeps the last of a duplicated key and fails on
/// 1e400 without saying where: both are refused here naming the path.
/// Other problems are left to tinygltf; no depth limit, as this pass keeps
/// no document.
void check_gltf_json(std::span<const uint8_t> bytes, const std::string& name) {
  const JsonProblem p = check_strict_json(gltf_json(bytes), std::numeric_limits<int>::max());
  if (p.kind == JsonProblem::Kind::DuplicateKey || p.kind == JsonProblem::Kind::NumberOverflow)
    throw InputError(InputError::Kind::Malformed, name, describe_json_problem(p));
}

std::string first_line(const std::string& s) {
  std::string out = s.substr(0, s.find('\n'));
  while (!out.empty() && (out.back() == '\r' || out.back() == ' ')) out.pop_back();
  return out;
}

/// Parses `bytes` into `model` through the sandbox; InputError when it cannot be.
void parse_model(std::span<const uint8_t> bytes, const std::string& name, const std::string& base_dir, FsSandbox& box,
                 tinygltf::Model& model) {
  tinygltf::TinyGLTF loader;
  tinygltf::FsCallbacks cb{};
  cb.FileExists = fs_exists;
  cb.ExpandFilePath = fs_expand;
  cb.ReadWholeFile = fs_read;
  cb.WriteWholeFile = fs_write;
  cb.user_data = &box;
  loader.SetFsCallbacks(cb);
  loader.SetImageLoader(keep_encoded_image, nullptr);
  // Image files of a scene on disk are the converter's to read (or, outside
  // the folder, to refuse with a warning), never tinygltf's. An in-memory
  // scene that names a file is refused outright.
  if (box.allow_files) {
    for (const std::string& uri : gltf::external_image_uris(bytes)) {
      std::error_code ec;
      const fs::path p = fs::weakly_canonical(box.root / gltf::uri_decode(uri), ec);
      if (!ec) box.deferred.insert(p);
    }
  }

  std::string err, warn;
  bool ok;
  if (bytes.size() > 0xffffffffull) throw InputError(InputError::Kind::Invalid, name, "file larger than 4 GiB");
  check_gltf_json(bytes, name);
  if (is_glb(bytes)) {
    ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base_dir);
  } else {
    ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                    unsigned(bytes.size()), base_dir);
  }
  if (!box.refused.empty())
    throw InputError(InputError::Kind::Forbidden, name,
                     "external URI '" + box.refused + "' refused: " +
                         (box.allow_files ? "only files inside the scene's folder may be read"
                                          : "inline scenes may not reference files (use data: URIs)"));
  if (!ok) {
    std::string msg = first_line(err.empty() ? warn : err);
    if (msg.empty()) msg = "not a valid glTF 2.0 file";
    throw InputError(InputError::Kind::Malformed, name, "invalid glTF: " + msg);
  }
}

/// Image files the converter asks for pass the same checks tinygltf's reads do.
ImageFileReader image_reader(const FsSandbox& box) {
  return [&box](const std::string& uri, std::vector<uint8_t>& out) -> std::string {
    if (!box.allow_files) return "inline scenes may not reference files (use data: URIs or a GLB)";
    fs::path resolved;
    if (!inside_root(box, (box.root / gltf::uri_decode(uri)).string(), resolved))
      return "refused: only files inside the scene's folder may be read";
    return read_file(resolved, box.max_bytes, out);
  };
}

/// The text of the scene file at `path`, within opt.max_file_bytes, and the sandbox of its folder.
std::string read_scene_file(const fs::path& path, const LoadOptions& opt, FsSandbox& box) {
  const std::string name = path.string();
  std::string text = read_input_file(name, name, "scene file", opt.max_file_bytes);
  std::error_code ec;
  box.allow_files = true;
  box.root = fs::weakly_canonical(fs::absolute(path).parent_path(), ec);
  box.max_bytes = opt.max_file_bytes;
  return text;
}

std::span<const uint8_t> text_bytes(const std::string& s) { return {reinterpret_cast<const uint8_t*>(s.data()), s.size()}; }

/// Parses the scene file at `path` and returns use(model, reader), the
/// reader confined to the file's folder.
template <typename Use>
auto with_file_model(const fs::path& path, const LoadOptions& opt, Use use) {
  FsSandbox box;
  const std::string text = read_scene_file(path, opt, box);
  tinygltf::Model model;
  parse_model(text_bytes(text), path.string(), box.root.string(), box, model);
  return use(model, image_reader(box));
}

/// Parses a glTF or GLB held in memory and returns use(model, reader), the
/// reader refusing every file (such a scene may only embed its data).
template <typename Use>
auto with_memory_model(std::span<const uint8_t> bytes, const std::string& name, Use use) {
  FsSandbox box;
  tinygltf::Model model;
  parse_model(bytes, name, "", box, model);
  return use(model, image_reader(box));
}

}  // namespace

Scene load_gltf_file(const fs::path& path, const LoadOptions& opt) {
  return with_file_model(path, opt, [&](const tinygltf::Model& m, const ImageFileReader& read) {
    return gltf_to_scene(m, path.string(), opt, read);
  });
}

SceneCost check_gltf_file(const fs::path& path, const LoadOptions& opt) {
  return with_file_model(path, opt, [&](const tinygltf::Model& m, const ImageFileReader& read) {
    return check_gltf_model(m, path.string(), opt, read);
  });
}

Scene load_gltf_memory(std::span<const uint8_t> bytes, const std::string& name, const LoadOptions& opt) {
  return with_memory_model(bytes, name, [&](const tinygltf::Model& m, const ImageFileReader& read) {
    return gltf_to_scene(m, name, opt, read);
  });
}

SceneCost check_gltf_memory(std::span<const uint8_t> bytes, const std::string& name, const LoadOptions& opt) {
  return with_memory_model(bytes, name, [&](const tinygltf::Model& m, const ImageFileReader& read) {
    return check_gltf_model(m, name, opt, read);
  });
}

}  // namespace tessera

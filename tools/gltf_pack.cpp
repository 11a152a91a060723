#include "tools/gltf_pack.h"

#include "core/input_error.h"
#include "core/input_file.h"
#include "core/strict_json.h"
#include "io/gltf_loader.h"
#include "server/base64.h"

#include <algorithm>
#include <cctype>

namespace tessera::cli {
namespace {

namespace fs = std::filesystem;

/// The scene loader's limit for one file, so that what it would refuse is not sent.
std::string read_bytes(const fs::path& p, const std::string& field, std::string_view what) {
  return read_input_file(p.string(), field, what, LoadOptions{}.max_file_bytes);
}

/// glTF URIs are percent-encoded ("my%20file.bin").
std::string percent_decode(const std::string& uri, const std::string& field) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] != '%') {
      out += uri[i];
      continue;
    }
    if (i + 2 >= uri.size() || !std::isxdigit(static_cast<unsigned char>(uri[i + 1])) ||
        !std::isxdigit(static_cast<unsigned char>(uri[i + 2])))
      throw InputError(InputError::Kind::Malformed, field, "bad percent-encoding in '" + uri + "'");
    out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
    i += 2;
  }
  return out;
}

/// The file a relative URI names inside `folder`; refused otherwise.
fs::path inside(const fs::path& folder, const std::string& uri, const std::string& field) {
  const auto refuse = [&](const std::string& why) {
    throw InputError(InputError::Kind::Forbidden, field,
                     "'" + uri + "' " + why + "; only files in the scene's folder are sent (or send a .glb)");
  };
  if (uri.find(':') != std::string::npos) refuse("is not a relative path");
  const fs::path rel(percent_decode(uri, field));
  if (rel.empty() || rel.is_absolute()) refuse("is not a relative path");
  for (const fs::path& part : rel)
    if (part == "..") refuse("leaves the folder");
  std::error_code ec;
  const fs::path base = fs::canonical(folder, ec);
  const fs::path target = fs::canonical(folder / rel, ec);
  if (ec) throw InputError(InputError::Kind::NotFound, field, "cannot read " + (folder / rel).string());
  const auto [b, t] = std::mismatch(base.begin(), base.end(), target.begin(), target.end());
  if (b != base.end()) refuse("links out of the folder");
  return target;
}

std::string image_mime(const nlohmann::json& image, const fs::path& file) {
  if (image.contains("mimeType") && image["mimeType"].is_string()) return image["mimeType"];
  std::string ext = file.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  return "application/octet-stream";
}

/// Replaces the file URIs of `doc[list]` by data: URIs.
void pack_list(nlohmann::json& doc, const char* list, const fs::path& folder, const std::string& file) {
  if (!doc.contains(list) || !doc[list].is_array()) return;
  for (size_t i = 0; i < doc[list].size(); ++i) {
    nlohmann::json& item = doc[list][i];
    if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
    const std::string uri = item["uri"];
    if (uri.rfind("data:", 0) == 0) continue;
    const std::string field = file + ": " + list + "[" + std::to_string(i) + "].uri";
    const fs::path target = inside(folder, uri, field);
    const std::string bytes = read_bytes(target, field, std::string(list) == "images" ? "image file" : "buffer file");
    const std::string mime = std::string(list) == "images" ? image_mime(item, target) : "application/octet-stream";
    item["uri"] = "data:" + mime + ";base64," +
                  server::base64_encode(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
}

}  // namespace

nlohmann::json pack_gltf(const fs::path& file) {
  const std::string name = file.string();
  nlohmann::json doc;
  // The server would see only one value of a duplicated key: refuse it here.
  const JsonProblem p = parse_strict_json(read_bytes(file, name, "scene file"), doc);
  if (!p.ok()) throw InputError(InputError::Kind::Malformed, name, describe_json_problem(p));
  if (!doc.is_object())
    throw InputError(InputError::Kind::Malformed, name, "not a glTF JSON document");
  const fs::path folder = file.has_parent_path() ? file.parent_path() : fs::path(".");
  pack_list(doc, "buffers", folder, name);
  pack_list(doc, "images", folder, name);
  return doc;
}

}  // namespace tessera::cli

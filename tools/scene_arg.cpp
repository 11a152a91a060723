#include "tools/scene_arg.h"

#include "core/input_error.h"
#include "core/input_file.h"
#include "io/gltf_loader.h"
#include "server/base64.h"
#include "server/scene_source.h"
#include "tools/cli_common.h"
#include "tools/gltf_pack.h"

#include <cctype>
#include <filesystem>

namespace tessera::cli {
namespace {

std::string lower_extension(const std::string& arg) {
  std::string ext = std::filesystem::path(arg).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

bool is_batch_file(const std::string& arg) { return lower_extension(arg) == ".json"; }

nlohmann::json scene_object(const std::string& arg) {
  const std::string ext = lower_extension(arg);
  if (ext == ".gltf") return {{"gltf", pack_gltf(arg)}};
  if (ext == ".glb") {
    const std::string bytes = read_input_file(arg, arg, "scene file", LoadOptions{}.max_file_bytes);
    return {{"glb_base64", server::base64_encode(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size())}};
  }
  if (!server::SceneLibrary::valid_name(arg))
    throw UsageError("SCENE '" + arg + "' is neither a scene name ([A-Za-z0-9._-]) nor a .gltf, .glb or batch .json file");
  return {{"name", arg}};
}

}  // namespace tessera::cli

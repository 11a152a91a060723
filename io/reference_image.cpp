#include "io/reference_image.h"

#include "core/input_error.h"
#include "core/input_file.h"
#include "io/exr_io.h"

namespace tessera {
namespace fs = std::filesystem;
namespace {

/// As any file a scene reads (LoadOptions::max_file_bytes).
constexpr uint64_t kMaxReferenceBytes = 1ull << 31;

}  // namespace

fs::path resolve_inside_folder(const fs::path& folder, const std::string& name, const std::string& field) {
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(fs::absolute(folder), ec);
  if (ec) throw InputError(InputError::Kind::NotFound, field, "cannot resolve the scene's folder");
  const fs::path rel(name);
  if (name.empty() || rel.is_absolute() || rel.has_root_name())
    throw InputError(InputError::Kind::Forbidden, field, "'" + name + "' must be a file name inside the scene's folder");
  // weakly_canonical follows symlinks, so a link pointing out is caught too.
  const fs::path resolved = fs::weakly_canonical(root / rel, ec);
  const fs::path inside = resolved.lexically_relative(root);
  if (ec || inside.empty() || *inside.begin() == ".." || *inside.begin() == ".")
    throw InputError(InputError::Kind::Forbidden, field, "'" + name + "' lies outside the scene's folder");
  if (!fs::is_regular_file(resolved, ec))
    throw InputError(InputError::Kind::NotFound, field, "no such file '" + name + "' in the scene's folder");
  return resolved;
}

RgbImage load_reference(const fs::path& path, int width, int height, const std::string& field,
                        const std::string& shown) {
  const std::string name = shown.empty() ? path.string() : shown;
  (void)check_input_file(path.string(), field, "reference image", kMaxReferenceBytes, name);
  RgbImage ref;
  try {
    ref = read_image(path.string());
  } catch (const InputError&) {
    // OIIO's message names the full path; the field and the given name say enough.
    throw InputError(InputError::Kind::Invalid, field, "'" + name + "' is not a readable RGB image (expected OpenEXR)");
  }
  if (ref.width != width || ref.height != height)
    throw InputError(InputError::Kind::Invalid, field,
                     "reference '" + name + "' is " + std::to_string(ref.width) + "x" + std::to_string(ref.height) +
                         " but the render is " + std::to_string(width) + "x" + std::to_string(height) +
                         " (set width/height to match)");
  return ref;
}

}  // namespace tessera

#pragma once
/// Loading the reference image a render is compared against. The config's
/// `reference` names a file inside the scene's folder (a server client must
/// not read arbitrary files through it), so it is resolved there and refused
/// if it would lead outside (.., absolute paths, symlinks out).
#include "core/image.h"

#include <filesystem>
#include <string>

namespace tessera {

/// `name` resolved inside `folder`; throws InputError (Forbidden) naming
/// `field` if it would leave the folder, NotFound if it is not a file.
[[nodiscard]] std::filesystem::path resolve_inside_folder(const std::filesystem::path& folder, const std::string& name,
                                                          const std::string& field);

/// Reads a reference image and checks it matches the render's size; errors
/// name `field` (e.g. "--reference" or "config.reference") and call the file
/// `shown` (default: the path; the server shows only the name it was given).
[[nodiscard]] RgbImage load_reference(const std::filesystem::path& path, int width, int height,
                                      const std::string& field, const std::string& shown = {});

}  // namespace tessera

#pragma once
/// Files named from outside (a config, a scene, a batch, an image) are read
/// only when they are regular files under a size limit: a FIFO or a device
/// would block or never end, a directory would read as empty or fail oddly,
/// and a huge file would be read whole before anything could refuse it.
#include <cstdint>
#include <string>
#include <string_view>

namespace tessera {

/// The limit for small text inputs such as configs and batch files.
inline constexpr uint64_t kMaxTextInputBytes = 16ull << 20;

/// Checks `path` (links followed) without opening it, for readers that open
/// files themselves (image libraries): it exists, is a regular file and
/// holds at most `max_bytes`. Returns its size. Otherwise InputError naming
/// `field` and calling the file `what` ("config file"), with its name added
/// when `field` is not the path itself: `shown`, or the path when empty
/// (the server shows only the name it was given).
uint64_t check_input_file(const std::string& path, const std::string& field, std::string_view what, uint64_t max_bytes,
                          const std::string& shown = {});

/// Reads `path` whole after the same checks, made on the opened file so that
/// it cannot change in between; the open never blocks (a FIFO is refused,
/// not waited on).
[[nodiscard]] std::string read_input_file(const std::string& path, const std::string& field, std::string_view what,
                                          uint64_t max_bytes);

}  // namespace tessera

#pragma once
/// The server's data directory: DIR/jobs.db (the job database), DIR/images/
/// (finished images, one file each) and DIR/lock, held with flock(2) for as
/// long as the server runs so a second server on the same directory is
/// refused, naming the process that holds it. The kernel drops the lock when
/// its holder dies, SIGKILL included, so a crash never leaves it stale.
#include "server/sqlite_db.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace tessera::server {

class DataDir {
 public:
  /// Creates DIR and DIR/images if need be and takes the lock; StoreError
  /// when DIR is not a usable directory or another process holds it.
  explicit DataDir(std::filesystem::path dir);
  ~DataDir();
  DataDir(const DataDir&) = delete;
  DataDir& operator=(const DataDir&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return dir_; }
  [[nodiscard]] std::string database_path() const { return (dir_ / "jobs.db").string(); }

  /// Writes `bytes` as images/NAME, all or nothing: a temporary file,
  /// fsync'd, renamed over NAME, the folder fsync'd. Returns "images/NAME",
  /// the form a job row stores. StoreError (disk full, unwritable) naming
  /// the file; the temporary file is removed.
  std::string write_image(const std::string& name, std::span<const uint8_t> bytes);
  /// The bytes of a stored "images/NAME"; StoreError when the row's path is
  /// not of that form or the file is missing or unreadable.
  [[nodiscard]] std::vector<uint8_t> read_image(const std::string& stored) const;
  /// Removes a stored image; a missing file is not an error.
  void remove_image(const std::string& stored) const;

 private:
  [[nodiscard]] std::filesystem::path image_file(const std::string& stored) const;

  std::filesystem::path dir_;
  int lock_fd_ = -1;
};

}  // namespace tessera::server

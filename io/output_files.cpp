#include "io/output_files.h"

#include "core/input_error.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <stdexcept>

namespace tessera {
namespace {

namespace fs = std::filesystem;

fs::path folder_of(const fs::path& p) { return p.parent_path().empty() ? fs::path(".") : p.parent_path(); }

// Two spellings of one file ("out.exr", "./out.exr") are one target.
fs::path identity(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  return ec ? fs::path(path) : p;
}

void sync_file(const std::string& path, const std::string& target) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(target + ": cannot sync the written file: " + std::strerror(err));
  }
  ::close(fd);
}

// Makes the renames themselves durable; a folder that cannot be synced
// (some file systems refuse) still holds the renamed files.
void sync_folder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

void write_all(const std::string& path, std::string_view text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      throw std::runtime_error(path + ": cannot write: " + std::strerror(err));
    }
    done += size_t(n);
  }
  if (::close(fd) != 0) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
}

}  // namespace

void check_output_path(const std::string& path, const std::string& field) {
  if (path.empty()) throw InputError(InputError::Kind::Invalid, field, "expected a file name, got an empty one");
  const auto fail = [&](InputError::Kind kind, const std::string& why) {
    throw InputError(kind, field, "cannot write '" + path + "': " + why);
  };
  const fs::path p(path);
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (fs::is_directory(st)) fail(InputError::Kind::Invalid, "it is a directory");
  if (!p.has_filename()) fail(InputError::Kind::Invalid, "it names a folder, not a file");
  if (fs::exists(st) && !fs::is_regular_file(st)) fail(InputError::Kind::Invalid, "it is not a regular file");
  const fs::path folder = folder_of(p);
  const fs::file_status fst = fs::status(folder, ec);
  if (!fs::exists(fst)) fail(InputError::Kind::NotFound, "the folder '" + folder.string() + "' does not exist");
  if (!fs::is_directory(fst)) fail(InputError::Kind::Invalid, "'" + folder.string() + "' is not a directory");
  // A new entry needs write and search permission on the folder (and a
  // file system mounted read-write: access() reports EROFS too).
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    fail(InputError::Kind::Forbidden,
         "the folder '" + folder.string() + "' is not writable (" + std::strerror(errno) + ")");
}

std::string staging_path(const std::string& target) {
  const fs::path p(target);
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + string&&.
  std::string name = ".";
  name += p.filename().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  return (p.parent_path() / name).string();
}

StagedOutputs::~StagedOutputs() { discard(); }

void StagedOutputs::stage(const std::string& target, const std::function<void(const std::string&)>& write) {
  const fs::path id = identity(target);
  for (const Entry& e : entries_)
    if (identity(e.target) == id) throw std::invalid_argument(target + ": the same file is written twice");
  // Registered before writing, so that a failure half-way removes the temporary.
  entries_.push_back({target, staging_path(target)});
  const std::string& tmp = entries_.back().temporary;
  const auto drop = [&] {
    std::error_code ec;
    fs::remove(entries_.back().temporary, ec);
    entries_.pop_back();
  };
  try {
    write(tmp);
    sync_file(tmp, target);
  } catch (const InputError&) {
    drop();
    throw;
  } catch (const std::runtime_error& e) {
    // The writer's message names the temporary; the user asked for the target.
    const std::string message = e.what();
    drop();
    throw std::runtime_error(message.rfind(target, 0) == 0 ? message : target + ": " + message);
  } catch (...) {
    drop();
    throw;
  }
}

void StagedOutputs::stage_text(const std::string& target, std::string_view text) {
  stage(target, [&](const std::string& tmp) { write_all(tmp, text); });
}

void StagedOutputs::commit() {
  // A target that turned into a directory since it was checked would fail
  // its rename after the earlier ones were done: refuse before any rename.
  for (const Entry& e : entries_) {
    std::error_code ec;
    if (fs::is_directory(e.target, ec)) {
      const std::string target = e.target;
      discard();
      throw std::runtime_error(target + ": cannot replace a directory");
    }
  }
  std::set<fs::path> folders;
  for (size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    if (std::rename(e.temporary.c_str(), e.target.c_str()) != 0) {
      const std::string message = e.target + ": cannot move the written file into place: " + std::strerror(errno);
      entries_.erase(entries_.begin(), entries_.begin() + std::ptrdiff_t(i));
      discard();
      throw std::runtime_error(message);
    }
    folders.insert(folder_of(e.target));
  }
  entries_.clear();
  for (const fs::path& f : folders) sync_folder(f);
}

void StagedOutputs::discard() noexcept {
  for (const Entry& e : entries_) {
    std::error_code ec;
    fs::remove(e.temporary, ec);
  }
  entries_.clear();
}

}  // namespace tessera

#include "server/data_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace tessera::server {
namespace {

std::string errno_text() { return std::strerror(errno); }

/// Image names are what the server makes: a job id and an extension.
bool valid_image_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || name.front() == '.') return false;
  for (char c : name)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || c == '.' || c == '-')) return false;
  return true;
}

void fsync_folder(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

DataDir::DataDir(std::filesystem::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  if (std::filesystem::exists(dir_, ec) && !std::filesystem::is_directory(dir_, ec))
    throw StoreError("--data-dir " + dir_.string() + ": exists and is not a directory");
  std::filesystem::create_directories(dir_ / "images", ec);
  if (ec) throw StoreError("--data-dir " + dir_.string() + ": cannot create it: " + ec.message());
  const std::filesystem::path lock = dir_ / "lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw StoreError("--data-dir " + dir_.string() + ": cannot open " + lock.string() + ": " + errno_text());
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[32] = {};
    const ssize_t n = ::pread(lock_fd_, buf, sizeof buf - 1, 0);
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (err == EWOULDBLOCK) {
      std::string pid = n > 0 ? std::string(buf, size_t(n)) : std::string("unknown");
      while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
      throw StoreError("--data-dir " + dir_.string() + ": in use by another tessera serve (pid " + pid +
                       "); stop it or give another --data-dir");
    }
    throw StoreError("--data-dir " + dir_.string() + ": cannot lock " + lock.string() + ": " + std::strerror(err));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, pid.data(), pid.size(), 0) != ssize_t(pid.size()))
    throw StoreError("--data-dir " + dir_.string() + ": cannot write " + lock.string() + ": " + errno_text());
  // Temporary files of writes a crash interrupted.
  for (const auto& e : std::filesystem::directory_iterator(dir_ / "images", ec))
    if (e.path().extension() == ".tmp") std::filesystem::remove(e.path(), ec);
}

DataDir::~DataDir() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

std::filesystem::path DataDir::image_file(const std::string& stored) const {
  const std::string prefix = "images/";
  if (stored.rfind(prefix, 0) != 0 || !valid_image_name(stored.substr(prefix.size())))
    throw StoreError(database_path() + ": a job row names the image '" + stored.substr(0, 80) +
                     "', not a file of " + (dir_ / "images").string());
  return dir_ / "images" / stored.substr(prefix.size());
}

std::string DataDir::write_image(const std::string& name, std::span<const uint8_t> bytes) {
  const std::string stored = "images/" + name;
  const std::filesystem::path final_path = image_file(stored);
  const std::filesystem::path tmp = final_path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw StoreError("cannot write " + tmp.string() + ": " + errno_text());
  auto fail = [&](const std::string& what) {
    const std::string msg = "cannot write " + final_path.string() + ": " + what + ": " + errno_text();
    ::close(fd);
    ::unlink(tmp.c_str());
    throw StoreError(msg);
  };
  for (size_t off = 0; off < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + off, bytes.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write");
    }
    off += size_t(n);
  }
  if (::fsync(fd) != 0) fail("fsync");
  if (::close(fd) != 0) {
    const std::string msg = "cannot write " + final_path.string() + ": close: " + errno_text();
    ::unlink(tmp.c_str());
    throw StoreError(msg);
  }
  if (::rename(tmp.c_str(), final_path.c_str()) != 0) {
    const std::string msg = "cannot rename " + tmp.string() + ": " + errno_text();
    ::unlink(tmp.c_str());
    throw StoreError(msg);
  }
  fsync_folder(final_path.parent_path());
  return stored;
}

std::vector<uint8_t> DataDir::read_image(const std::string& stored) const {
  const std::filesystem::path p = image_file(stored);
  std::ifstream in(p, std::ios::binary);
  if (!in) throw StoreError("cannot read " + p.string() + ": " + errno_text());
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw StoreError("cannot read " + p.string());
  return bytes;
}

void DataDir::remove_image(const std::string& stored) const {
  std::error_code ec;
  std::filesystem::remove(image_file(stored), ec);
}

}  // namespace tessera::server

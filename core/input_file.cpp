#include "core/input_file.h"

#include "core/input_error.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace tessera {
namespace {

using Kind = InputError::Kind;

struct Subject {
  const std::string& path;
  const std::string& field;
  std::string_view what;
  const std::string& shown;

  /// "config file", or "reference image 'ref.exr'" when the field is an option.
  [[nodiscard]] std::string named() const {
    std::string s(what);
    if (field != path) s += " '" + (shown.empty() ? path : shown) + "'";
    return s;
  }
  [[noreturn]] void fail(Kind kind, const std::string& message) const { throw InputError(kind, field, message); }
  [[noreturn]] void fail_errno(int err) const {
    if (err == ENOENT || err == ENOTDIR) fail(Kind::NotFound, "no such " + named());
    fail(err == EACCES || err == EPERM ? Kind::Forbidden : Kind::NotFound,
         "cannot read the " + named() + ": " + std::strerror(err));
  }
};

const char* file_type(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

uint64_t check_stat(const struct stat& st, const Subject& s, uint64_t max_bytes) {
  // A directory where a file was named counts as no such file (a 404 to the
  // server); a FIFO or a device is a wrong kind of file.
  if (!S_ISREG(st.st_mode))
    s.fail(S_ISDIR(st.st_mode) ? Kind::NotFound : Kind::Invalid,
           "the " + s.named() + " is " + file_type(st.st_mode) + ", expected a regular file");
  const auto size = uint64_t(st.st_size);
  if (size > max_bytes)
    s.fail(Kind::Invalid, "the " + s.named() + " is " + std::to_string(size) + " bytes, larger than the limit of " +
                              std::to_string(max_bytes));
  return size;
}

}  // namespace

uint64_t check_input_file(const std::string& path, const std::string& field, std::string_view what, uint64_t max_bytes,
                          const std::string& shown) {
  const Subject s{path, field, what, shown};
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) s.fail_errno(errno);
  return check_stat(st, s, max_bytes);
}

std::string read_input_file(const std::string& path, const std::string& field, std::string_view what,
                            uint64_t max_bytes) {
  const std::string shown;
  const Subject s{path, field, what, shown};
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) s.fail_errno(errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) s.fail_errno(errno);
  const uint64_t size = check_stat(st, s, max_bytes);
  std::string out(size, '\0');
  size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::read(fd, out.data() + done, out.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) s.fail_errno(errno);
    if (n == 0) break;  // shrunk while being read: what is there is the file
    done += size_t(n);
  }
  out.resize(done);
  return out;
}

}  // namespace tessera

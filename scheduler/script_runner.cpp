#include "scheduler/script_runner.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

extern char** environ;

namespace tessera {
namespace {

/// Closes a file descriptor when it goes out of scope.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

bool write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data.remove_prefix(size_t(n));
  }
  return true;
}

}  // namespace

std::string ScriptResult::last_line() const {
  std::string last, line;
  for (const char ch : output + "\n") {
    if (ch == '\n' || ch == '\r') {
      if (!line.empty()) last = line;
      line.clear();
    } else {
      line += ch;
    }
  }
  return last;
}

std::filesystem::path data_dir() {
  // The executable's own folder, not a path compiled in: the same lookup
  // serves the build tree (build/<folder>/exe, build/share/tessera) and an
  // install (<prefix>/bin/tessera, <prefix>/share/tessera).
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return (exe.parent_path().parent_path() / TESSERA_DATA_SUBDIR).lexically_normal();
}

std::string python_interpreter() {
  if (const char* p = std::getenv("TESSERA_PYTHON"); p && *p) return p;
  std::error_code ec;
  const std::filesystem::path venv = data_dir() / "venv/bin/python3";
  if (std::filesystem::exists(venv, ec)) return venv.string();
  if (std::filesystem::exists("/usr/bin/python3", ec)) return "/usr/bin/python3";
  return "python3";
}

std::string tools_dir() {
  if (const char* p = std::getenv("TESSERA_TOOLS_DIR"); p && *p) return p;
  return (data_dir() / "tools").string();
}

ScriptResult run_tool_script(const std::string& script, const std::vector<std::string>& args, std::string_view input) {
  std::vector<std::string> argv{python_interpreter(), tools_dir() + "/" + script};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_process(std::move(argv), input);
}

ScriptResult run_process(std::vector<std::string> argv_s, std::string_view input) {
  ScriptResult res;
  // Standard input: an unlinked temporary file holding `input`.
  std::string tmpl = (std::filesystem::temp_directory_path() / "tessera-stdin-XXXXXX").string();
  Fd in{::mkstemp(tmpl.data())};
  if (in.fd < 0) {
    res.output = "cannot create a temporary file";
    return res;
  }
  ::unlink(tmpl.c_str());
  if (!write_all(in.fd, input) || ::lseek(in.fd, 0, SEEK_SET) != 0) {
    res.output = "cannot write the script's input";
    return res;
  }
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
    res.output = "cannot create a pipe";
    return res;
  }
  Fd out_r{pipe_fds[0]}, out_w{pipe_fds[1]};

  const std::string program = argv_s.at(0);
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in.fd, 0);
  posix_spawn_file_actions_adddup2(&fa, out_w.fd, 1);
  posix_spawn_file_actions_adddup2(&fa, out_w.fd, 2);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, program.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(out_w.fd);
  out_w.fd = -1;
  if (rc != 0) {
    res.output = "cannot run " + program;
    return res;
  }
  res.started = true;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(out_r.fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    res.output.append(buf, size_t(n));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  res.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  // posix_spawnp reports a missing program as exit status 127 from the child.
  if (res.exit_code == 127 && res.output.empty()) res.started = false;
  return res;
}

}  // namespace tessera

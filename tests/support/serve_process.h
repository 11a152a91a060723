#pragma once
/// `tessera serve` as a child process on a free loopback port, for the
/// tests that signal it, kill it (SIGKILL mid-render) and start it again.
/// Give every one `--ephemeral` or its own `--data-dir`: tests run in
/// parallel, and two servers cannot share a data directory.
#include <httplib.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace tessera::test {

class ServeProcess {
 public:
  /// Starts TESSERA_BINARY serve --port 0 `args...` and waits (at most 20 s)
  /// for its "listening on" line; port() is -1 when it never came. The
  /// client talks to it on loopback, whatever --host it listens on.
  explicit ServeProcess(const std::vector<std::string>& args) {
    int out[2];
    if (::pipe(out) != 0) return;
    std::vector<std::string> all = {TESSERA_BINARY, "serve", "--port", "0"};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&fa, out[0]);
    if (posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    ::close(out[1]);
    out_ = out[0];
    // "tessera serve: listening on http://127.0.0.1:PORT ..."
    std::string text;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (pid_ > 0 && text.find('\n') == std::string::npos && std::chrono::steady_clock::now() < end) {
      pollfd p{out_, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      char buf[512];
      const ssize_t n = ::read(out_, buf, sizeof buf);
      if (n <= 0) break;
      text.append(buf, size_t(n));
    }
    if (const size_t at = text.find("://", text.find("listening on ")); at != std::string::npos)
      if (const size_t colon = text.find(':', at + 3); colon != std::string::npos) port_ = std::atoi(text.c_str() + colon + 1);
    first_line_ = text.substr(0, text.find('\n'));
  }
  ~ServeProcess() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) ::close(out_);
  }
  ServeProcess(const ServeProcess&) = delete;
  ServeProcess& operator=(const ServeProcess&) = delete;

  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] const std::string& first_line() const { return first_line_; }
  void signal(int sig) const { ::kill(pid_, sig); }
  /// The exit status (128 + the signal when killed by one), or −1 if it has
  /// not exited within `limit`.
  int wait_exit(std::chrono::milliseconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (!exited_ && std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return exited_ ? status_ : -1;
  }
  /// SIGKILL, at once: what a crash or the OOM killer does.
  int kill_hard() {
    signal(SIGKILL);
    return wait_exit(std::chrono::seconds(10));
  }
  [[nodiscard]] httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_connection_timeout(5, 0);
    c.set_read_timeout(60, 0);
    return c;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  int port_ = -1;
  bool exited_ = false;
  int status_ = -1;
  std::string first_line_;
};

}  // namespace tessera::test

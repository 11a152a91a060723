// `tessera serve --log` (the real binary): one line per request on stderr,
// `ADDRESS:PORT TOKEN METHOD PATH STATUS BYTES`, the address from the socket
// (never from a header a client can forge), the token by its name (never
// the token itself), the status and body size the client received.
#include "support/serve_process.h"
#include "support/server_fixture.h"
#include "support/temp_dir.h"

#include <fcntl.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace tessera::test {
namespace {

using namespace std::chrono_literals;

const std::string kAlice = "alice-token-0123456789abcdef";

/// While alive, what this process writes to stderr goes to a file.
class StderrToFile {
 public:
  explicit StderrToFile(const std::string& path) : path_(path) {
    std::fflush(stderr);
    saved_ = ::dup(STDERR_FILENO);
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ::dup2(fd, STDERR_FILENO);
    ::close(fd);
  }
  ~StderrToFile() { restore(); }
  void restore() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
    saved_ = -1;
  }
  [[nodiscard]] std::vector<std::string> lines() const {
    std::ifstream f(path_);
    std::vector<std::string> out;
    for (std::string l; std::getline(f, l);) out.push_back(l);
    return out;
  }

 private:
  std::string path_;
  int saved_ = -1;
};

struct Sent {
  std::string token, method, path;
  int status;
  size_t bytes;
};

TEST(ServerRequestLog, OneLinePerRequestWithAddressTokenNameMethodPathStatusAndBytes) {
  TempDir dir;
  std::ofstream(dir / "tokens") << kAlice << " alice\n";
  // The server inherits this process's stderr: the file.
  StderrToFile log((dir / "stderr.txt").string());
  ServeProcess s({"--ephemeral", "--scenes", source_path("scenes"), "--token-file", (dir / "tokens").string(), "--log"});
  ASSERT_GT(s.port(), 0) << "tessera serve did not start";

  auto c = s.client();
  // A forged address in a header: the log must not believe it.
  const httplib::Headers alice = {{"Authorization", "Bearer " + kAlice}, {"X-Forwarded-For", "203.0.113.9"}};
  std::vector<Sent> sent;
  auto note = [&](const httplib::Result& r, const std::string& token, const std::string& method, const std::string& path) {
    ASSERT_TRUE(r) << method << " " << path;
    sent.push_back({token, method, path, r->status, r->body.size()});
  };
  note(c.Get("/healthz"), "-", "GET", "/healthz");
  note(c.Get("/v1/scenes", alice), "alice", "GET", "/v1/scenes");
  note(c.Get("/v1/scenes"), "-", "GET", "/v1/scenes");  // no token: 401
  note(post_json(c, "/v1/render", render_body(inline_box()), alice), "alice", "POST", "/v1/render");
  note(c.Get("/v1/jobs/jnothing", alice), "alice", "GET", "/v1/jobs/jnothing");
  EXPECT_EQ(sent[2].status, 401);
  EXPECT_EQ(sent[3].status, 200);
  EXPECT_EQ(sent[4].status, 404);

  // Each line is written just after its answer: wait for the last.
  const std::regex line(R"(^(\S+):(\d+) (\S+) (\S+) (\S+) (\d+) (\d+)$)");
  std::vector<std::smatch> found;
  std::vector<std::string> lines;
  for (int i = 0; i < 200; ++i) {
    lines = log.lines();
    size_t n = 0;
    for (const std::string& l : lines) n += std::regex_match(l, line);
    if (n >= sent.size()) break;
    std::this_thread::sleep_for(10ms);
  }
  log.restore();
  std::vector<std::string> request_lines;
  for (const std::string& l : lines)
    if (std::regex_match(l, line)) request_lines.push_back(l);
  ASSERT_EQ(request_lines.size(), sent.size()) << "stderr:\n" << [&] {
    std::string all;
    for (const auto& l : lines) all += l + "\n";
    return all;
  }();
  // A line is written after its answer, so two may come out of order: each
  // request must have exactly one line, wherever it is.
  std::multiset<std::string> want, got;
  for (const Sent& x : sent)
    want.insert(x.token + " " + x.method + " " + x.path + " " + std::to_string(x.status) + " " + std::to_string(x.bytes));
  for (const std::string& l : request_lines) {
    SCOPED_TRACE(l);
    std::smatch m;
    ASSERT_TRUE(std::regex_match(l, m, line));
    EXPECT_EQ(m[1], "127.0.0.1");
    const int port = std::stoi(m[2]);
    EXPECT_GT(port, 0);
    EXPECT_NE(port, s.port()) << "the client's port, not the server's";
    got.insert(m[3].str() + " " + m[4].str() + " " + m[5].str() + " " + m[6].str() + " " + m[7].str());
  }
  EXPECT_EQ(got, want);
  for (const std::string& l : lines) {
    EXPECT_EQ(l.find(kAlice), std::string::npos) << "the token itself was logged: " << l;
    EXPECT_EQ(l.find("203.0.113.9"), std::string::npos) << "the forged address was logged: " << l;
  }
}

TEST(ServerRequestLog, NothingIsLoggedWithoutTheFlag) {
  TempDir dir;
  StderrToFile log((dir / "stderr.txt").string());
  ServeProcess s({"--ephemeral", "--scenes", source_path("scenes")});
  ASSERT_GT(s.port(), 0);
  auto c = s.client();
  for (const char* path : {"/healthz", "/v1/scenes"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
  }
  // With --log the lines would be there by now (the test above waits far less).
  std::this_thread::sleep_for(200ms);
  log.restore();
  EXPECT_TRUE(log.lines().empty()) << log.lines().front();
}

}  // namespace
}  // namespace tessera::test

// libFuzzer target: raw bytes as one connection's requests (pipelined,
// malformed, any method and path) through cpp-httplib's parser, this
// server's pre-routing checks, its routes and its error handlers, with no
// socket. Every answer must be an HTTP answer with a JSON error body for
// errors, and never a 500.
#include "server/render_server.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

tessera::server::RenderServer& fuzz_server() {
  static tessera::server::RenderServer* srv = [] {
    tessera::server::ServerOptions o;
    o.port = 0;
    o.scenes_dir = TESSERA_FUZZ_SCENES;
    o.max_pixels = 32 * 32;
    o.max_samples = 32 * 32 * 4;
    o.max_threads = 1;
    o.max_depth = 8;
    o.max_queue = 4;
    o.keep_jobs = 4;
    o.max_body_bytes = 1u << 20;
    return new tessera::server::RenderServer(o);  // lives for the process: the dispatcher thread with it
  }();
  return *srv;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string out = fuzz_server().answer_bytes(std::string_view(reinterpret_cast<const char*>(data), size));
  // Every answer starts with a status line; none is a 500.
  for (size_t p = out.find("HTTP/1.1 "); p != std::string::npos; p = out.find("HTTP/1.1 ", p + 1))
    if (out.compare(p + 9, 3, "500") == 0) __builtin_trap();
  return 0;
}

// libFuzzer target: an HTTP request body through the server's strict JSON
// parser and the render request's validation: config keys and values,
// limits, and the scene spec (names, inline glTF, base64 GLB) down to the
// scene load. Bad input must end in an ApiError or InputError (a 4xx).
#include "server/api_error.h"
#include "server/json_body.h"
#include "server/render_request.h"
#include "server/scene_source.h"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace {

tessera::server::ServerOptions fuzz_options() {
  tessera::server::ServerOptions o;
  o.max_pixels = 64 * 64;
  o.max_samples = 64 * 64 * 16;
  o.max_threads = 2;
  o.max_depth = 16;
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera::server;
  static const ServerOptions opt = fuzz_options();
  static SceneLibrary scenes(TESSERA_FUZZ_SCENES);
  static tessera::PreparedSceneCache prepared(0);  // nothing kept between inputs
  try {
    const Json body = parse_json_body(std::string_view(reinterpret_cast<const char*>(data), size));
    (void)parse_render_request(body, scenes, prepared, opt);
  } catch (const ApiError& e) {
    if (e.status() >= 500 && e.status() != 503) __builtin_trap();  // bad input is never a 5xx
  } catch (const tessera::InputError&) {
  }
  return 0;
}

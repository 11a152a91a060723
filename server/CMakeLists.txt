# The HTTP render service (`tessera serve`). Debian's cpp-httplib is a
# compiled library without a CMake config: its pkg-config Cflags (OpenSSL,
# zlib, brotli support) change class layouts, so every user must compile
# with them or the ABI breaks.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(tessera_server
  api_error.cpp
  base64.cpp
  batch.cpp
  dispatcher.cpp
  job.cpp
  job_store.cpp
  json_body.cpp
  metrics.cpp
  peer_watch.cpp
  preview_png.cpp
  render_request.cpp
  render_server.cpp
  scene_source.cpp
)
target_link_libraries(tessera_server PUBLIC tessera_scheduler PkgConfig::HTTPLIB)

# The HTTP render service (`tessera serve`). Debian's cpp-httplib is a
# compiled library without a CMake config: its pkg-config Cflags (OpenSSL,
# zlib, brotli support) change class layouts, so every user must compile
# with them or the ABI breaks.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# The job database; OpenSSL's libcrypto for the SHA-256 that stores a scene
# once however many jobs send it and the constant-time token compare;
# libssl for TLS (--tls-cert) (libssl-dev: cpp-httplib's headers need it too).
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto SSL)

add_library(tessera_server
  access_tokens.cpp
  api_error.cpp
  base64.cpp
  batch.cpp
  batch_summary.cpp
  connection_pool.cpp
  connection_stream.cpp
  content_hash.cpp
  data_dir.cpp
  dispatcher.cpp
  http_server.cpp
  job.cpp
  job_database.cpp
  memory_budget.cpp
  job_store.cpp
  json_body.cpp
  metrics.cpp
  preview_png.cpp
  render_request.cpp
  render_server.cpp
  scene_source.cpp
  sqlite_db.cpp
  text_table.cpp
  tls_context.cpp
)
target_link_libraries(tessera_server PUBLIC tessera_scheduler PkgConfig::HTTPLIB SQLite::SQLite3 PRIVATE OpenSSL::SSL OpenSSL::Crypto)

# The web page (server/web/) compiled in: web_assets.cpp is generated from
# the folder's files and rebuilt when one changes, or when one is added or
# removed (the glob is rechecked at every build).
file(GLOB TESSERA_WEB_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
list(SORT TESSERA_WEB_FILES)
string(JOIN "|" web_files_arg ${TESSERA_WEB_FILES})
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DFILES=${web_files_arg} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake
  DEPENDS ${TESSERA_WEB_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake
  COMMENT "Embedding server/web/ into web_assets.cpp"
  VERBATIM)
target_sources(tessera_server PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)

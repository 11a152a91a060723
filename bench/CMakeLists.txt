# Benchmarks: see README (filled by the performance work).
if(TARGET tessera_server)
  # The HTTP service's overhead against the library, and its requests/s.
  add_executable(tessera_service_bench service_bench.cpp)
  target_link_libraries(tessera_service_bench PRIVATE tessera_server)
  target_compile_definitions(tessera_service_bench PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

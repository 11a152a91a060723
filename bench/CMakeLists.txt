# Benchmarks: see README (filled by the performance work).
if(TARGET tessera_server)
  # The HTTP service's overhead against the library, and its requests/s.
  add_executable(tessera_service_bench service_bench.cpp)
  target_link_libraries(tessera_service_bench PRIVATE tessera_server)
  target_compile_definitions(tessera_service_bench PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# `tessera bench sampler` (tools/bench_sampler_command.cpp is its front end).
add_library(tessera_bench_sampler STATIC sampler_bench.cpp)
target_include_directories(tessera_bench_sampler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_bench_sampler PUBLIC tessera_scheduler)

# The specialised render path against the full-featured one (render_features.h).
add_executable(render_path_bench render_path_bench.cpp)
target_link_libraries(render_path_bench PRIVATE tessera_scheduler)
target_compile_definitions(render_path_bench PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Tessera beside Mitsuba 3 on the seed setup: time ratio and time to equal error.
add_executable(tessera_peer_bench peer_bench.cpp)
target_link_libraries(tessera_peer_bench PRIVATE tessera_scheduler)
target_compile_definitions(tessera_peer_bench PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

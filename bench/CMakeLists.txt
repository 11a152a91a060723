# Benchmarks (`tessera bench ...`): the logic lives here, the CLI only parses
# arguments. Embree is an optional, bench-only comparison: found quietly, and
# the product builds and runs without it.
add_library(tessera_bench STATIC
  bench_util.cpp
  build_bench.cpp
  ray_set.cpp
  render_bench.cpp
  tlas_model_bench.cpp
  traverse_bench.cpp
)
target_include_directories(tessera_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_bench PUBLIC tessera_scheduler)
find_package(embree 3 QUIET)
if(embree_FOUND)
  message(STATUS "Embree ${embree_VERSION} found: tessera bench traverse compares against it")
  target_sources(tessera_bench PRIVATE embree_tracer.cpp)
  target_link_libraries(tessera_bench PRIVATE embree)
  target_compile_definitions(tessera_bench PRIVATE TESSERA_HAVE_EMBREE=1)
endif()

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

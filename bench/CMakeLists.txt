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

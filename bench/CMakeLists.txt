# Benchmarks (`tessera bench ...` and the standalone executables below): the
# logic lives here, the CLI only parses arguments. Embree is an optional,
# bench-only comparison: found quietly; nothing in the product links it.
add_library(tessera_bench STATIC
  bench_util.cpp
  build_bench.cpp
  limit_bench.cpp
  ray_set.cpp
  render_bench.cpp
  sampler_bench.cpp
  scene_set.cpp
  tlas_model_bench.cpp
  traverse_bench.cpp
)
target_link_libraries(tessera_bench PUBLIC tessera_scheduler)
# The lab's reference variants that the benchmarks time beside the product's
# (Möller–Trumbore triangles, pbrt-v4's exact Owen loop).
target_link_libraries(tessera_bench PRIVATE tessera_lab)
find_package(embree 3 QUIET)
if(embree_FOUND)
  message(STATUS "Embree ${embree_VERSION} found: tessera bench traverse compares against it")
  target_sources(tessera_bench PRIVATE embree_tracer.cpp)
  target_link_libraries(tessera_bench PRIVATE embree)
  target_compile_definitions(tessera_bench PRIVATE TESSERA_HAVE_EMBREE=1)
endif()

# The HTTP service's overhead against the library, and its requests/s.
add_executable(tessera_service_bench service_bench.cpp)
target_link_libraries(tessera_service_bench PRIVATE tessera_server)
target_compile_definitions(tessera_service_bench PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The specialised variant against the full-featured one (render/render_variants.h).
add_executable(variant_bench variant_bench.cpp)
target_link_libraries(variant_bench PRIVATE tessera_scheduler)
target_compile_definitions(variant_bench PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Tessera beside Mitsuba 3 on the reference setup: time ratio and time to equal error.
add_executable(tessera_peer_bench peer_bench.cpp)
# The lab for time_to_error and converge's sampler list, so both compare alike.
target_link_libraries(tessera_peer_bench PRIVATE tessera_bench tessera_lab)
target_compile_definitions(tessera_peer_bench PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The job store: accept latency with the durable commit, listing, restart time,
# and many jobs through two restarts.
add_executable(tessera_job_store_bench job_store_bench.cpp)
target_link_libraries(tessera_job_store_bench PRIVATE tessera_server)
target_compile_definitions(tessera_job_store_bench PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Budgets that are used: the share of each time limit a render uses, and how
# close to each relMSE target it stops, over many seeds.
add_executable(tessera_budget_bench budget_bench.cpp)
target_link_libraries(tessera_budget_bench PRIVATE tessera_bench)
target_compile_definitions(tessera_budget_bench PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Benchmarks: see README (filled by the performance work).

# `tessera bench sampler` (tools/bench_sampler_command.cpp is its front end).
add_library(tessera_bench_sampler STATIC sampler_bench.cpp)
target_include_directories(tessera_bench_sampler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_bench_sampler PUBLIC tessera_scheduler)

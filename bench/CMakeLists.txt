# Benchmarks: see README (filled by the performance work).

# The specialised render path against the full-featured one (render_features.h).
add_executable(render_path_bench render_path_bench.cpp)
target_link_libraries(render_path_bench PRIVATE tessera_scheduler)
target_compile_definitions(render_path_bench PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

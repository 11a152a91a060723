add_library(tessera_scheduler adaptive_plan.cpp arena_pool.cpp flip_metric.cpp prepared_scene.cpp progressive_plan.cpp render_outputs.cpp render_scene.cpp render_session.cpp
  render_stats.cpp script_runner.cpp tile_order.cpp tile_scheduler.cpp work_progress.cpp)
target_link_libraries(tessera_scheduler PUBLIC tessera_render TBB::tbb)
# The helper scripts (tools/*.py) and an optional venv live in this folder
# relative to the executable's parent (script_runner.cpp).
target_compile_definitions(tessera_scheduler PRIVATE TESSERA_DATA_SUBDIR="${CMAKE_INSTALL_DATADIR}/tessera")

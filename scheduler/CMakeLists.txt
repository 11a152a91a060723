add_library(tessera_scheduler
  arena_pool.cpp
  convergence_study.cpp
  flip_metric.cpp
  progressive_plan.cpp
  render_stats.cpp
  render_session.cpp
  renderer.cpp
  scaling_study.cpp
  schedule_sim.cpp
  script_runner.cpp
  tile_order.cpp
  tile_scheduler.cpp
)
target_include_directories(tessera_scheduler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_scheduler PUBLIC tessera_core TBB::tbb)
# Where the helper scripts (tools/*.py) and an optional .venv live.
target_compile_definitions(tessera_scheduler PRIVATE TESSERA_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")

add_library(tessera_scheduler
  arena_pool.cpp
  render_stats.cpp
  renderer.cpp
  tile_order.cpp
  tile_scheduler.cpp
)
target_include_directories(tessera_scheduler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_scheduler PUBLIC tessera_core TBB::tbb)

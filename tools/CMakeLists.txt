# The stability cases (tessera stability and tests/stability_*), a library of their own.
add_library(tessera_stability STATIC stability_cases.cpp stability_geometry_cases.cpp stability_limit_cases.cpp
  stability_render_cases.cpp stability_scenes.cpp stability_shading_cases.cpp)
target_include_directories(tessera_stability PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_stability PUBLIC tessera_scheduler)

add_library(tessera_cli STATIC cli_common.cpp converge_command.cpp render_command.cpp scale_command.cpp
  stability_command.cpp)
target_include_directories(tessera_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_cli PUBLIC tessera_scheduler tessera_stability)
target_sources(tessera_cli PRIVATE serve_command.cpp)
target_link_libraries(tessera_cli PUBLIC tessera_server)
target_sources(tessera_cli PRIVATE bench_sampler_command.cpp)
target_link_libraries(tessera_cli PRIVATE tessera_bench_sampler)
target_sources(tessera_cli PRIVATE bench_command.cpp)
target_link_libraries(tessera_cli PRIVATE tessera_bench)

add_executable(tessera tessera.cpp)
target_link_libraries(tessera PRIVATE tessera_cli)

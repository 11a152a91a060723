add_library(tessera_cli STATIC cli_common.cpp render_command.cpp)
target_include_directories(tessera_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_cli PUBLIC tessera_scheduler)
target_sources(tessera_cli PRIVATE bench_sampler_command.cpp)
target_link_libraries(tessera_cli PRIVATE tessera_bench_sampler)

add_executable(tessera tessera.cpp)
target_link_libraries(tessera PRIVATE tessera_cli)

add_library(tessera_cli STATIC cli_common.cpp render_command.cpp bench_command.cpp)
target_include_directories(tessera_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_cli PUBLIC tessera_scheduler tessera_bench)

add_executable(tessera tessera.cpp)
target_link_libraries(tessera PRIVATE tessera_cli)

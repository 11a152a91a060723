add_library(tessera_cli STATIC cli_common.cpp converge_command.cpp render_command.cpp scale_command.cpp)
target_include_directories(tessera_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_cli PUBLIC tessera_scheduler)
target_sources(tessera_cli PRIVATE serve_command.cpp)
target_link_libraries(tessera_cli PUBLIC tessera_server)

add_executable(tessera tessera.cpp)
target_link_libraries(tessera PRIVATE tessera_cli)

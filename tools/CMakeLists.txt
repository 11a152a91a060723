# Thin front ends: argument parsing and printing; the logic lives in the libraries.
add_library(tessera_cli STATIC cli_common.cpp cli_main.cpp)
target_link_libraries(tessera_cli PUBLIC tessera_scheduler)
target_compile_definitions(tessera_cli PRIVATE TESSERA_VERSION="${PROJECT_VERSION}")

# The product: render and serve.
add_executable(tessera tessera.cpp render_command.cpp serve_command.cpp)
target_link_libraries(tessera PRIVATE tessera_cli tessera_server)

# The lab commands, which `tessera` runs through this executable.
add_executable(tessera-lab tessera_lab.cpp bench_command.cpp bench_sampler_command.cpp converge_command.cpp
  scale_command.cpp stability_command.cpp)
target_link_libraries(tessera-lab PRIVATE tessera_cli tessera_lab tessera_bench)

install(TARGETS tessera tessera-lab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

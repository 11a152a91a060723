# Thin front ends: argument parsing and printing; the logic lives in the libraries.
add_library(tessera_cli STATIC cli_common.cpp cli_main.cpp config_flags.cpp)
target_link_libraries(tessera_cli PUBLIC tessera_scheduler)
target_compile_definitions(tessera_cli PRIVATE TESSERA_VERSION="${PROJECT_VERSION}")

# The HTTP API's client side (submit, jobs): cpp-httplib's client, and the
# server's base64 and text table, so both ends write them alike.
add_library(tessera_client STATIC api_client.cpp event_stream.cpp gltf_pack.cpp job_follow.cpp progress_line.cpp
  scene_arg.cpp server_url.cpp)
target_link_libraries(tessera_client PUBLIC tessera_cli tessera_server)

# The product: render and serve, and the client commands.
add_executable(tessera tessera.cpp render_command.cpp serve_command.cpp submit_command.cpp jobs_command.cpp)
target_link_libraries(tessera PRIVATE tessera_cli tessera_client tessera_server)
if(TESSERA_WITH_MPI)
  target_link_libraries(tessera PRIVATE tessera_cluster)
  target_sources(tessera PRIVATE serve_ranks.cpp)
  set_source_files_properties(render_command.cpp serve_command.cpp PROPERTIES COMPILE_DEFINITIONS TESSERA_WITH_MPI=1)
endif()

# The lab commands, which `tessera` runs through this executable.
add_executable(tessera-lab tessera_lab.cpp bench_command.cpp bench_sampler_command.cpp converge_command.cpp
  scale_command.cpp scale_ranks.cpp stability_command.cpp)
target_link_libraries(tessera-lab PRIVATE tessera_cli tessera_lab tessera_bench)

# The helper scripts beside the executables, in the build tree as in an
# install (scheduler/script_runner.cpp finds them from the executable).
set(TESSERA_SCRIPTS flip_metric.py plot_common.py plot_convergence.py plot_scaling.py)
set(data_dir ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/tessera)
foreach(script ${TESSERA_SCRIPTS})
  configure_file(${script} ${data_dir}/tools/${script} COPYONLY)
endforeach()
# The build tree's venv is the repository's .venv (tools/bootstrap.sh flip).
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/.venv ${data_dir}/venv SYMBOLIC)

install(TARGETS tessera tessera-lab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${TESSERA_SCRIPTS} DESTINATION ${CMAKE_INSTALL_DATADIR}/tessera/tools)
install(FILES ${PROJECT_SOURCE_DIR}/scenes/cornell-bunny.gltf ${PROJECT_SOURCE_DIR}/scenes/cornell-bunny.bin
  DESTINATION ${CMAKE_INSTALL_DATADIR}/tessera/scenes)

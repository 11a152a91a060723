# One frame across MPI ranks; only MPI's users link it, so a build without
# MPI is the rest of the tree unchanged.
add_library(tessera_cluster cluster_stats.cpp distributed_pass.cpp frame_hash.cpp job_channel.cpp link_probe.cpp mpi_frame.cpp
  mpi_runtime.cpp mpi_wire.cpp tile_state.cpp tile_worker.cpp)
target_link_libraries(tessera_cluster PUBLIC tessera_scheduler MPI::MPI_CXX)
# What frame_hash.cpp mixes in, so that ranks of different builds refuse to share a frame.
execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE tessera_git_describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set_source_files_properties(frame_hash.cpp PROPERTIES COMPILE_DEFINITIONS
  "TESSERA_BUILD_ID=\"${PROJECT_VERSION} ${tessera_git_describe}\"")

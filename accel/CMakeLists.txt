add_library(tessera_accel accel.cpp blas.cpp bvh_builder.cpp tlas.cpp wide_blas.cpp wide_bvh.cpp)
target_link_libraries(tessera_accel PUBLIC tessera_scene TBB::tbb)

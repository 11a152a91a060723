add_library(tessera_core
  accel.cpp
  tlas.cpp
  wide_blas.cpp
  wide_bvh.cpp
  area_lights.cpp
  blas.cpp
  bvh_builder.cpp
  exr_io.cpp
  film.cpp
  gltf_loader.cpp
  gltf_to_scene.cpp
  halton_sampler.cpp
  path_integrator.cpp
  render_config.cpp
  scene.cpp
)
include(${CMAKE_CURRENT_SOURCE_DIR}/sampler_sources.cmake OPTIONAL)
target_sources(tessera_core PRIVATE ${TESSERA_SAMPLER_SOURCES})
target_include_directories(tessera_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_core PUBLIC glm::glm nlohmann_json::nlohmann_json PRIVATE TinyGLTF::TinyGLTF PkgConfig::OIIO)
# Exact IEEE operations, no fused multiply-add contraction: the watertight
# triangle test needs an edge shared by two triangles to evaluate to exactly
# opposite values (a*b - c*d contracted to fma(a, b, -c*d) is not
# antisymmetric), and the SIMD and scalar kernels must agree bit for bit.
target_compile_options(tessera_core PUBLIC -ffp-contract=off)
target_link_libraries(tessera_core PUBLIC TBB::tbb)

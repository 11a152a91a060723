add_library(tessera_core
  accel.cpp
  area_lights.cpp
  blas.cpp
  bvh_builder.cpp
  error_metrics.cpp
  exr_io.cpp
  film.cpp
  gltf_loader.cpp
  gltf_to_scene.cpp
  halton_sampler.cpp
  path_integrator.cpp
  reference_image.cpp
  render_config.cpp
  scene.cpp
)
include(${CMAKE_CURRENT_SOURCE_DIR}/sampler_sources.cmake OPTIONAL)
target_sources(tessera_core PRIVATE ${TESSERA_SAMPLER_SOURCES})
target_include_directories(tessera_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_core PUBLIC glm::glm nlohmann_json::nlohmann_json PRIVATE TinyGLTF::TinyGLTF PkgConfig::OIIO)

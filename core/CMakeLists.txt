add_library(tessera_core
  accel.cpp
  tlas.cpp
  wide_blas.cpp
  wide_bvh.cpp
  area_lights.cpp
  blas.cpp
  bsdf_albedo.cpp
  bvh_builder.cpp
  error_metrics.cpp
  exr_io.cpp
  film.cpp
  gltf_accessors.cpp
  gltf_image_uris.cpp
  gltf_loader.cpp
  gltf_materials.cpp
  gltf_to_scene.cpp
  halton_sampler.cpp
  light_sampler.cpp
  path_integrator.cpp
  path_integrator_record.cpp
  reference_image.cpp
  render_config.cpp
  render_features.cpp
  scene.cpp
  texture_decode.cpp
)
include(${CMAKE_CURRENT_SOURCE_DIR}/sampler_sources.cmake OPTIONAL)
target_sources(tessera_core PRIVATE ${TESSERA_SAMPLER_SOURCES})
target_include_directories(tessera_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_core PUBLIC glm::glm nlohmann_json::nlohmann_json TBB::tbb PRIVATE TinyGLTF::TinyGLTF PkgConfig::OIIO)
# No fused multiply-add contraction: the packet triangle filter
# (triangle_packet.h) must form the sheared vertex coordinates exactly as the
# scalar test does, and with -march=native g++ contracts x + s·z to an FMA in
# one and not necessarily the other (tests/triangle_packet_test.cpp). The
# double edge functions alone would be immune; the float shear is not.
set(TESSERA_FP_FLAGS -ffp-contract=off)
target_compile_options(tessera_core PUBLIC ${TESSERA_FP_FLAGS})

# The path loop is compiled once per render path (kRenderPaths in
# render_features.h), each in its own translation unit so that every path
# gets the compiler's full inlining budget.
set(TESSERA_RENDER_PATH_COUNT 10)
math(EXPR last_path "${TESSERA_RENDER_PATH_COUNT} - 1")
foreach(path RANGE ${last_path})
  add_library(tessera_path_${path} OBJECT path_integrator_paths.cpp)
  target_compile_definitions(tessera_path_${path} PRIVATE TESSERA_RENDER_PATH=${path})
  target_include_directories(tessera_path_${path} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(tessera_path_${path} PRIVATE glm::glm nlohmann_json::nlohmann_json TBB::tbb)
  target_compile_options(tessera_path_${path} PRIVATE ${TESSERA_FP_FLAGS})
  target_sources(tessera_core PRIVATE $<TARGET_OBJECTS:tessera_path_${path}>)
endforeach()
set_source_files_properties(path_integrator.cpp PROPERTIES COMPILE_DEFINITIONS TESSERA_RENDER_PATH_COUNT=${TESSERA_RENDER_PATH_COUNT})

add_library(tessera_io environment_image.cpp exr_io.cpp gltf_accessors.cpp gltf_image_uris.cpp gltf_loader.cpp gltf_materials.cpp
  gltf_to_scene.cpp image_output.cpp output_files.cpp reference_image.cpp scene_budget.cpp texture_decode.cpp tonemap.cpp)
target_link_libraries(tessera_io PUBLIC tessera_scene nlohmann_json::nlohmann_json PRIVATE TinyGLTF::TinyGLTF PkgConfig::OIIO)

add_library(tessera_scene feature_set.cpp scene.cpp)
target_link_libraries(tessera_scene PUBLIC tessera_core)

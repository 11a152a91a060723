add_library(tessera_render adaptive_spec.cpp camera_choice.cpp config_environment.cpp config_reference.cpp environment_choice.cpp json_fields.cpp error_metrics.cpp film.cpp path_integrator.cpp
  path_integrator_record.cpp render_config.cpp scene_features.cpp stratum_order.cpp)
target_link_libraries(tessera_render PUBLIC tessera_shading tessera_lights tessera_io nlohmann_json::nlohmann_json)

# The path loop is compiled once per variant (kRenderVariants in
# render_variants.h), each in its own translation unit so that every variant
# gets the compiler's full inlining budget.
set(TESSERA_VARIANT_COUNT 13)
math(EXPR last_variant "${TESSERA_VARIANT_COUNT} - 1")
foreach(v RANGE ${last_variant})
  add_library(tessera_variant_${v} OBJECT path_integrator_variant.cpp)
  target_compile_definitions(tessera_variant_${v} PRIVATE TESSERA_VARIANT=${v})
  target_link_libraries(tessera_variant_${v} PRIVATE tessera_shading tessera_lights nlohmann_json::nlohmann_json)
  target_sources(tessera_render PRIVATE $<TARGET_OBJECTS:tessera_variant_${v}>)
endforeach()
set_source_files_properties(path_integrator.cpp PROPERTIES COMPILE_DEFINITIONS TESSERA_VARIANT_COUNT=${TESSERA_VARIANT_COUNT})

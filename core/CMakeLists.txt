# The basics every other library builds on: header-only math, rays, boxes
# and images, and the readers of outside input (files, strict JSON).
add_library(tessera_core STATIC input_file.cpp strict_json.cpp)
# Includes are prefixed by folder ("core/math.h") from the source root.
target_include_directories(tessera_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_core PUBLIC glm::glm nlohmann_json::nlohmann_json)
# No fused multiply-add contraction: the packet triangle filter
# (accel/triangle_packet.h) must form the sheared vertex coordinates exactly
# as the scalar test does, and with -march=native g++ contracts x + s·z to an
# FMA in one and not necessarily the other (tests/accel/triangle_packet_test.cpp).
# The float edge functions' exact signs depend on it too.
target_compile_options(tessera_core PUBLIC -ffp-contract=off)
# GLM's functions always inlined: otherwise g++ keeps glm::normalize a call
# at over a hundred sites of the path loop (2% of a render); with
# contraction off, inlining cannot change a result.
target_compile_definitions(tessera_core PUBLIC GLM_FORCE_INLINE)

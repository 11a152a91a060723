# Header-only basics every other library builds on.
add_library(tessera_core INTERFACE)
# Includes are prefixed by folder ("core/math.h") from the source root.
target_include_directories(tessera_core INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_core INTERFACE glm::glm)
# No fused multiply-add contraction: the packet triangle filter
# (accel/triangle_packet.h) must form the sheared vertex coordinates exactly
# as the scalar test does, and with -march=native g++ contracts x + s·z to an
# FMA in one and not necessarily the other (tests/accel/triangle_packet_test.cpp).
# The float edge functions' exact signs depend on it too.
target_compile_options(tessera_core INTERFACE -ffp-contract=off)

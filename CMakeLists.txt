cmake_minimum_required(VERSION 3.25)
project(tessera LANGUAGES CXX VERSION 0.2.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TESSERA_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
# A string, not option(): option() is a BOOL and turns any value into ON/OFF.
set(TESSERA_SANITIZE "" CACHE STRING "Build with a sanitizer: address (ASan+UBSan) or thread")
set_property(CACHE TESSERA_SANITIZE PROPERTY STRINGS "" address thread)
if(TESSERA_SANITIZE AND NOT TESSERA_SANITIZE MATCHES "^(address|thread)$")
  message(FATAL_ERROR "TESSERA_SANITIZE must be empty, address or thread (got '${TESSERA_SANITIZE}')")
endif()
# libFuzzer targets over every parser of outside input (tests/fuzz/,
# tools/fuzz.sh): clang only, ASan and UBSan on, the whole tree instrumented.
option(TESSERA_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(TESSERA_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TESSERA_FUZZ needs clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
endif()
# Off by default: the main build (tools/bootstrap.sh render) needs only the
# `tessera` executable; the test build turns this on.
option(TESSERA_BUILD_TESTS "Build the GoogleTest suite" OFF)

set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra)
if(TESSERA_NATIVE)
  add_compile_options(-march=native)
endif()
if(TESSERA_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(TESSERA_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(TESSERA_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# One frame across MPI ranks (cluster/, `tessera render --mpi`): AUTO builds
# it when MPI is found, ON insists on it, OFF leaves it out.
set(TESSERA_MPI AUTO CACHE STRING "Build the MPI frame distribution: AUTO, ON or OFF")
set_property(CACHE TESSERA_MPI PROPERTY STRINGS AUTO ON OFF)
string(TOUPPER "${TESSERA_MPI}" tessera_mpi_mode)
if(NOT tessera_mpi_mode MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "TESSERA_MPI must be AUTO, ON or OFF (got '${TESSERA_MPI}')")
endif()
set(TESSERA_WITH_MPI OFF)
if(NOT tessera_mpi_mode STREQUAL "OFF")
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(TESSERA_WITH_MPI ON)
  elseif(tessera_mpi_mode STREQUAL "ON")
    message(FATAL_ERROR "TESSERA_MPI=ON but no MPI C++ library was found (Debian: libopenmpi-dev)")
  endif()
endif()
message(STATUS "tessera: MPI frame distribution ${TESSERA_WITH_MPI}")

find_package(TBB 2021 REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's OpenImageIO CMake config demands the CLI tools and an OpenCV path: use pkg-config.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO>=2.4)

include(GNUInstallDirs)

# One library per folder, each linking only the ones below it
# (docs/architecture.md; tests/layering_test.py checks the includes).
add_subdirectory(core)       # math, rays, boxes, images, input errors and files, strict JSON
add_subdirectory(sampling)   # samplers and warps
add_subdirectory(scene)      # the scene description
add_subdirectory(accel)      # BVHs, triangle tests, hit filters
add_subdirectory(shading)    # BSDFs and material evaluation
add_subdirectory(lights)     # light sampling
add_subdirectory(io)         # glTF, EXR, textures, reference images
add_subdirectory(render)     # the integrator and its variants, config, film
add_subdirectory(scheduler)  # tiles on threads, sessions, stats
if(TESSERA_WITH_MPI)
  add_subdirectory(cluster)  # one frame across MPI ranks: rank 0 hands out tiles
endif()
add_subdirectory(server)     # the HTTP service
add_subdirectory(lab)        # studies and the stability cases
add_subdirectory(bench)      # benchmarks
add_subdirectory(tools)      # the command-line front ends

if(TESSERA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(TESSERA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

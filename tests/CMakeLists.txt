# One GoogleTest executable per <folder>/*_test.cpp file, discovered by
# ctest; the folders mirror the libraries. A new test file needs no edit here.
include(GoogleTest)
file(GLOB_RECURSE TESSERA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# Helpers shared by the tests, included as "support/...".
add_library(tessera_test_support STATIC support/test_scenes.cpp)
target_include_directories(tessera_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# OpenImageIO too: the CLI test reads the EXR header attributes back; the
# server for its base64 encoder.
target_link_libraries(tessera_test_support PUBLIC tessera_scheduler tessera_server GTest::gtest PkgConfig::OIIO)
target_compile_definitions(tessera_test_support PUBLIC
  TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TESSERA_BINARY="$<TARGET_FILE:tessera>")
foreach(src ${TESSERA_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tessera_test_support tessera_lab tessera_server tessera_client GTest::gtest_main)
  add_dependencies(${name} tessera tessera-lab)
  # *_slow_test.cpp: tests of tens of seconds, labelled "slow" (ctest -LE slow skips them).
  set(labels "")
  if(name MATCHES "_slow_test$")
    set(labels LABELS slow)
  endif()
  if(TESSERA_SANITIZE STREQUAL "thread")
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "TSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tsan.supp history_size=7" ${labels})
  elseif(TESSERA_SANITIZE STREQUAL "address")
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp" ${labels})
  elseif(labels)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60 PROPERTIES ${labels})
  else()
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The folders' include graph follows their CMake links, one way.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.py ${PROJECT_SOURCE_DIR})

# An install into a temporary prefix works without the source tree.
add_test(NAME install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/install_test.sh ${PROJECT_BINARY_DIR})

# The web page in headless Chromium (labelled "browser"). Debian's
# python3-selenium is importable by Debian's own interpreter only.
find_program(TESSERA_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT TESSERA_SYSTEM_PYTHON3)
  set(TESSERA_SYSTEM_PYTHON3 ${Python3_EXECUTABLE})
endif()
add_test(NAME web_page
  COMMAND ${TESSERA_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/server/web_page_test.py
          $<TARGET_FILE:tessera> ${PROJECT_SOURCE_DIR} --screenshot ${CMAKE_CURRENT_BINARY_DIR}/web-page.png)
set_tests_properties(web_page PROPERTIES LABELS browser TIMEOUT 300)

# One frame across MPI ranks against one process (cluster/), when MPI is built.
if(TESSERA_WITH_MPI)
  foreach(case matches_np2 matches_np3 progressive singleton hash_mismatch buffer_mismatch load_failure hung_rank
      without_flag scale_ranks)
    add_test(NAME mpi_frame_${case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/mpi_frame_test.sh ${case} $<TARGET_FILE:tessera>
              ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
    set_tests_properties(mpi_frame_${case} PROPERTIES TIMEOUT 120)
  endforeach()
  # The service across MPI ranks against one process.
  foreach(case answers_np2 answers_np3 scene_mismatch rank_killed)
    add_test(NAME mpi_serve_${case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/mpi_serve_test.sh ${case} $<TARGET_FILE:tessera>
              ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
    set_tests_properties(mpi_serve_${case} PROPERTIES TIMEOUT 180)
  endforeach()
else()
  # Without MPI the mpi_* cases are not built; --mpi must say so.
  add_test(NAME mpi_not_built
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/mpi_not_built_test.sh $<TARGET_FILE:tessera> ${PROJECT_SOURCE_DIR})
endif()

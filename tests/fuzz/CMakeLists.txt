# libFuzzer targets (clang's -fsanitize=fuzzer), built with ASan and UBSan
# when the whole tree is configured with TESSERA_FUZZ=ON; tools/fuzz.sh
# builds and runs them over the seed corpora in corpus/.
foreach(target gltf request http)
  add_executable(${target}_fuzz ${target}_fuzz.cpp)
  target_link_libraries(${target}_fuzz PRIVATE tessera_server)
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
  # A scene folder of one triangle: named scenes load and render in
  # milliseconds even with the sanitizers, so inputs that render stay fast.
  target_compile_definitions(${target}_fuzz PRIVATE TESSERA_FUZZ_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
endforeach()

# Sampler sources beyond halton_sampler.cpp (included by core/CMakeLists.txt).
set(TESSERA_SAMPLER_SOURCES ${CMAKE_CURRENT_LIST_DIR}/owen_scrambling.cpp)

# Experiments beside the product: error-vs-time and thread-scaling studies,
# the schedule simulator and the numerical-stability case library. Only the
# `tessera-lab` commands and the tests link it.
add_library(tessera_lab STATIC convergence_study.cpp equal_error.cpp rank_model.cpp scaling_report.cpp scaling_study.cpp schedule_sim.cpp
  stability_cases.cpp stability_geometry_cases.cpp stability_limit_cases.cpp stability_render_cases.cpp
  stability_scenes.cpp stability_shading_cases.cpp)
target_link_libraries(tessera_lab PUBLIC tessera_scheduler)
# The reference variants the benchmarks and tests compare the product
# against: Möller–Trumbore triangles and pbrt-v4's exact Owen loop
# (tessera_bench links the lab for them).
target_sources(tessera_lab PRIVATE halton_owen_pbrt.cpp moller_test.cpp)

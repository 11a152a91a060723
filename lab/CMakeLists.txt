# Experiments beside the product: error-vs-time and thread-scaling studies,
# the schedule simulator and the numerical-stability case library. Only the
# `tessera-lab` commands and the tests link it.
add_library(tessera_lab STATIC convergence_study.cpp scaling_report.cpp scaling_study.cpp schedule_sim.cpp
  stability_cases.cpp stability_geometry_cases.cpp stability_limit_cases.cpp stability_render_cases.cpp
  stability_scenes.cpp stability_shading_cases.cpp)
target_link_libraries(tessera_lab PUBLIC tessera_scheduler)
# The reference variant the traversal benchmark compares the product against:
# Möller–Trumbore triangles (tessera_bench links the lab for it).
target_sources(tessera_lab PRIVATE moller_test.cpp)

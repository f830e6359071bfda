# Detumbler core (detumble.md §2-3): Bezier path, torque check, PSO. No DDS inside (style.md 3).
grapple_library(grapple_detumble
  SOURCES
    src/euler.cpp
    src/bezier_path.cpp
    src/torque_check.cpp
    src/duration_search.cpp
    src/pso.cpp
    src/paper_cases.cpp
  PUBLIC_DEPS Eigen3::Eigen)

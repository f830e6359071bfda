# Detumbler core (detumble.md §2-3): Bezier path, torque check, PSO, the scenario mapping and
# the workspace check on the model's inverse kinematics. No DDS inside (style.md 3).
grapple_library(grapple_detumble
  SOURCES
    src/euler.cpp
    src/bezier_path.cpp
    src/torque_check.cpp
    src/evaluator.cpp
    src/pso.cpp
    src/warm_start.cpp
    src/paper_cases.cpp
    src/from_scenario.cpp
    src/workspace.cpp
  PUBLIC_DEPS grapple_model grapple_scenario Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)

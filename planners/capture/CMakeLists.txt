# Capture planner core (capture.md §4, issue 5): target prediction, approach path, null-space
# IEM descent. No DDS inside (style.md 3).
grapple_library(grapple_capture
  SOURCES
    src/target_motion.cpp
    src/path.cpp
    src/iem_gradient.cpp
    src/planner.cpp
    src/from_scenario.cpp
  PUBLIC_DEPS grapple_model grapple_contact grapple_scenario Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)

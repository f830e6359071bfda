# Control laws (detumble.md §4, mission.md phases APPROACH and DETUMBLING): coordination
# control after capture, joint-space tracking before it, a hold law. No DDS inside (style.md 3);
# the grapple-controller participant wires these to the bus.
grapple_library(grapple_control
  SOURCES
    src/common.cpp
    src/combined_model.cpp
    src/coordination.cpp
    src/joint_tracking.cpp
    src/from_scenario.cpp
  PUBLIC_DEPS grapple_model grapple_detumble grapple_scenario Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)

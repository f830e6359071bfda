grapple_test(grapple_capture_test
  SOURCES
    target_motion_test.cpp
    path_test.cpp
    iem_gradient_test.cpp
    planner_test.cpp
  DEPS grapple_capture grapple_scenario
  TIMEOUT 300)

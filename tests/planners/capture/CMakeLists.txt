grapple_test(grapple_capture_test
  SOURCES
    target_motion_test.cpp
    path_test.cpp
    iem_gradient_test.cpp
    planner_test.cpp
  DEPS grapple_capture grapple_scenario
  TIMEOUT 300)

# Runs the grapple-analyze binary (participants/analyze).
if(TARGET grapple-analyze)
  grapple_test(grapple_analyze_capture_test
    SOURCES analyze_capture_test.cpp
    DEPS nlohmann_json::nlohmann_json
    TIMEOUT 120)
  add_dependencies(grapple_analyze_capture_test grapple-analyze)
endif()

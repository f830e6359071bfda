grapple_test(grapple_capture_test
  SOURCES
    target_motion_test.cpp
    path_test.cpp
    iem_gradient_test.cpp
    planner_test.cpp
  DEPS grapple_capture grapple_scenario
  TIMEOUT 300)
grapple_test(grapple_capture_force_limit_test
  SOURCES force_limit_test.cpp
  DEPS grapple_capture grapple_scenario grapple_contact
  TIMEOUT 300)
# Its own binary: it interposes malloc.
grapple_test(grapple_capture_alloc_test
  SOURCES alloc_test.cpp
  DEPS grapple_capture grapple_scenario grapple_test_alloc_counter)

# Runs the grapple-analyze binary (participants/analyze).
if(TARGET grapple-analyze)
  grapple_test(grapple_analyze_capture_test
    SOURCES analyze_capture_test.cpp
    DEPS nlohmann_json::nlohmann_json grapple_test_support
    TIMEOUT 120)
  add_dependencies(grapple_analyze_capture_test grapple-analyze)
endif()

# The participant, multi-process, with a fake state publisher (own domain and run id).
if(TARGET grapple-capture-planner)
  grapple_executable(grapple-capture-fake-states
    SOURCES fake_states.cpp
    DEPS grapple_capture grapple_scenario grapple_bus CLI11::CLI11)
  grapple_test(grapple_capture_node_test
    SOURCES node_test.cpp
    DEPS grapple_capture grapple_scenario grapple_bus grapple_test_support
    TIMEOUT 180
    LABELS bus)
  add_dependencies(grapple_capture_node_test grapple-capture-planner grapple-capture-fake-states)
endif()

grapple_test(grapple_detumble_test
  SOURCES
    bezier_test.cpp
    torque_check_test.cpp
    duration_test.cpp
    pso_test.cpp
    workspace_test.cpp
  DEPS grapple_detumble grapple_scenario grapple_model
  TIMEOUT 300)

# Replaces the global operator new, hence its own executable.
grapple_test(grapple_detumble_alloc_test
  SOURCES alloc_test.cpp
  DEPS grapple_detumble)

# The participant, multi-process (own domain and run id; the test publishes the capture event).
if(TARGET grapple-detumbler)
  grapple_test(grapple_detumbler_node_test
    SOURCES node_test.cpp
    DEPS grapple_detumble grapple_scenario grapple_model grapple_bus grapple_test_support
    TIMEOUT 300
    LABELS bus)
  add_dependencies(grapple_detumbler_node_test grapple-detumbler)
endif()

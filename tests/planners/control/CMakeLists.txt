grapple_test(grapple_control_test
  SOURCES
    combined_model_test.cpp
    coordination_test.cpp
    joint_tracking_test.cpp
    closed_loop_test.cpp
  DEPS grapple_control grapple_detumble grapple_scenario grapple_model
  TIMEOUT 300)

# Its own binary: it interposes malloc.
grapple_test(grapple_control_alloc_test
  SOURCES alloc_test.cpp
  DEPS grapple_control grapple_detumble grapple_scenario grapple_test_alloc_counter)

# Against the Bullet plant (a truth that is not our model); own binary (links Bullet).
grapple_test(grapple_control_plant_test
  SOURCES plant_test.cpp
  DEPS grapple_control grapple_detumble grapple_scenario grapple_plant
  TIMEOUT 300)

grapple_test(grapple_model_test
  SOURCES urdf_test.cpp kinematics_test.cpp dynamics_test.cpp capture_test.cpp alloc_test.cpp
  DEPS grapple_model grapple_test_alloc_counter)

grapple_test(grapple_detumble_test
  SOURCES
    bezier_test.cpp
    torque_check_test.cpp
    duration_test.cpp
    pso_test.cpp
  DEPS grapple_detumble)

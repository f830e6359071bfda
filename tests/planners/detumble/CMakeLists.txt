grapple_test(grapple_detumble_test
  SOURCES
    bezier_test.cpp
    torque_check_test.cpp
    duration_test.cpp
    pso_test.cpp
  DEPS grapple_detumble)

# Replaces the global operator new, hence its own executable.
grapple_test(grapple_detumble_alloc_test
  SOURCES alloc_test.cpp
  DEPS grapple_detumble)

grapple_test(test_monitor_introspect
  SOURCES test_introspect.cpp
  DEPS grapple_introspect yaml-cpp)

# Flags, echo/hz loops (fake source and clock), list/info formatting: no DDS.
grapple_test(test_monitor_cli
  SOURCES test_cli.cpp
  DEPS grapple_monitor)

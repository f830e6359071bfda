grapple_test(test_monitor_introspect
  SOURCES test_introspect.cpp
  DEPS grapple_introspect yaml-cpp)

# Flags, echo/hz loops (fake source and clock), list/info formatting: no DDS.
grapple_test(test_monitor_cli
  SOURCES test_cli.cpp
  DEPS grapple_monitor)

# grapple-monitor against grapple-bus-demo, both vendor directions (DDS, several processes).
if(TARGET grapple-monitor AND TARGET grapple-bus-demo)
  grapple_test(test_monitor_processes
    SOURCES test_processes.cpp
    DEPS grapple_bus grapple_test_support nlohmann_json::nlohmann_json
    TIMEOUT 60
    LABELS dds)
  add_dependencies(test_monitor_processes grapple-monitor grapple-bus-demo)
endif()

grapple_test(test_monitor_schema
  SOURCES test_schema.cpp
  DEPS grapple_introspect grapple_test_support)

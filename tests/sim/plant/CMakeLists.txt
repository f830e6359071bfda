grapple_test(grapple_plant_test
  SOURCES plant_test.cpp
  DEPS grapple_plant grapple_mission_log grapple_scenario grapple_contact grapple_model grapple_control grapple_detumble fmt::fmt
  TIMEOUT 300)

# Multi-process tests of grapple-plant on the bus, with a trivial command source.
grapple_executable(grapple-test-zero-commander SOURCES zero_commander.cpp DEPS grapple_bus CLI11::CLI11)
grapple_test(grapple_plant_node_test
  SOURCES plant_node_test.cpp
  DEPS grapple_plant_node grapple_test_support nlohmann_json::nlohmann_json
  TIMEOUT 120
  LABELS dds)
add_dependencies(grapple_plant_node_test grapple-plant grapple-test-zero-commander)
if(TARGET grapple-monitor)
  add_dependencies(grapple_plant_node_test grapple-monitor)
endif()
if(TARGET grapple-analyze)
  add_dependencies(grapple_plant_node_test grapple-analyze)
endif()
# Own binary: it interposes malloc.
grapple_test(grapple_plant_alloc_test
  SOURCES alloc_test.cpp
  DEPS grapple_plant grapple_scenario grapple_test_alloc_counter)

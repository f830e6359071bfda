# grapple-controller: the library without DDS, and the whole mission as processes on the bus.
grapple_test(grapple_controller_unit_test
  SOURCES controller_unit_test.cpp
  DEPS grapple_controller_node grapple_scenario)

if(TARGET grapple-controller AND TARGET grapple-plant AND TARGET grapple-capture-planner AND TARGET grapple-detumbler)
  grapple_test(grapple_controller_mission_test
    SOURCES controller_mission_test.cpp
    DEPS grapple_bus grapple_scenario grapple_test_support nlohmann_json::nlohmann_json
    TIMEOUT 300
    LABELS dds)
  add_dependencies(grapple_controller_mission_test grapple-controller grapple-plant grapple-capture-planner
                   grapple-detumbler)
endif()

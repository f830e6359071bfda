if(TARGET grapple-analyze AND TARGET grapple-launch AND TARGET grapple-logger)
  grapple_test(grapple_report_test
    SOURCES report_test.cpp
    DEPS grapple_mission_log grapple_scenario nlohmann_json::nlohmann_json grapple_test_support
    TIMEOUT 300
    LABELS bus)
  add_dependencies(grapple_report_test grapple-analyze grapple-launch grapple-plant grapple-capture-planner
                   grapple-detumbler grapple-controller grapple-logger)
endif()
if(TARGET grapple-analyze)
  grapple_test(grapple_analyze_mission_test
    SOURCES mission_command_test.cpp
    DEPS nlohmann_json::nlohmann_json grapple_test_support
    TIMEOUT 120)
  add_dependencies(grapple_analyze_mission_test grapple-analyze)
endif()

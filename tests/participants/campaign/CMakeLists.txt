if(TARGET grapple-campaign)
  grapple_test(grapple_campaign_test
    SOURCES campaign_test.cpp
    DEPS grapple_campaign grapple_scenario yaml-cpp nlohmann_json::nlohmann_json grapple_test_support
    TIMEOUT 300
    LABELS bus)
  add_dependencies(grapple_campaign_test grapple-campaign grapple-analyze grapple-launch grapple-plant
                   grapple-capture-planner grapple-detumbler grapple-controller grapple-logger)
endif()

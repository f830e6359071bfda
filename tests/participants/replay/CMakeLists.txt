if(TARGET grapple-replay AND TARGET grapple-launch AND TARGET grapple-logger)
  grapple_test(grapple_replay_test
    SOURCES replay_test.cpp
    DEPS nlohmann_json::nlohmann_json grapple_test_support
    TIMEOUT 300
    LABELS bus)
  add_dependencies(grapple_replay_test grapple-replay grapple-analyze grapple-launch grapple-plant
                   grapple-capture-planner grapple-detumbler grapple-controller grapple-logger)
endif()

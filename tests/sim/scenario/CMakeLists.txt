grapple_test(grapple_scenario_test
  SOURCES
    scenario_test.cpp
    shipped_scenarios_test.cpp
  DEPS grapple_scenario
)

# Runs the grapple-analyze binary (participants/analyze).
if(TARGET grapple-analyze)
  grapple_test(grapple_analyze_iem_test
    SOURCES analyze_iem_test.cpp
    DEPS nlohmann_json::nlohmann_json grapple_test_support
  )
  add_dependencies(grapple_analyze_iem_test grapple-analyze)
endif()

# Malformed YAML and URDF, mutated at random for a bounded time (30 s in all; issue 14).
grapple_test(grapple_loader_fuzz_test
  SOURCES fuzz_test.cpp
  DEPS grapple_scenario grapple_model grapple_test_support
  TIMEOUT 120)

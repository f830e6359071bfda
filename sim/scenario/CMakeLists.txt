# Scenario files (mission.md "Scenarios", docs/scenarios.md): YAML -> validated plain structs.
grapple_library(grapple_scenario
  SOURCES
    src/impact_prediction.cpp
    src/scenario.cpp
    src/yaml_reader.cpp
  PUBLIC_DEPS grapple_model grapple_contact Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp
)

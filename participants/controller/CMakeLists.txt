# grapple-controller: the participant library (message checks, the loop on the bus around
# mission::Controller) and a thin main.
grapple_library(grapple_controller_node
  SOURCES controller_node.cpp
  PUBLIC_DEPS grapple_mission grapple_bus grapple_scenario grapple_participant_options grapple_participant_convert grapple_participant_profile
              nlohmann_json::nlohmann_json
  PRIVATE_DEPS grapple_detumble grapple_participant_one_writer fmt::fmt)
target_include_directories(grapple_controller_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
grapple_executable(grapple-controller SOURCES main.cpp DEPS grapple_controller_node grapple_participant_cli)

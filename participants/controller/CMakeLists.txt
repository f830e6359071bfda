# grapple-controller: the bus-free step protocol (controller_core: message checks, conversions,
# what a step needs, the answer; grapple-analyze mission runs it in one process), the
# participant library (the loop on the bus around it) and a thin main.
grapple_library(grapple_controller_core
  SOURCES controller_core.cpp
  PUBLIC_DEPS grapple_mission grapple_messages grapple_scenario grapple_model
  PRIVATE_DEPS grapple_detumble grapple_participant_convert fmt::fmt)
target_include_directories(grapple_controller_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
grapple_library(grapple_controller_node
  SOURCES controller_node.cpp
  PUBLIC_DEPS grapple_controller_core grapple_bus grapple_scenario grapple_participant_options grapple_participant_convert
              grapple_participant_profile nlohmann_json::nlohmann_json
  PRIVATE_DEPS grapple_participant_one_writer grapple_participant_heartbeat fmt::fmt)
grapple_executable(grapple-controller SOURCES main.cpp DEPS grapple_controller_node grapple_participant_cli)

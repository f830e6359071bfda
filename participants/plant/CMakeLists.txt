# grapple-plant: the bus-free step protocol (plant_core: conversions, command checks, digest,
# events; grapple-analyze mission runs it in one process), the participant library (the loop on
# the bus) and a thin main.
grapple_library(grapple_plant_core
  SOURCES plant_core.cpp
  PUBLIC_DEPS grapple_plant grapple_messages grapple_scenario grapple_mission_log spdlog::spdlog
  PRIVATE_DEPS grapple_participant_convert fmt::fmt)
target_include_directories(grapple_plant_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
grapple_library(grapple_plant_node
  SOURCES plant_node.cpp
  PUBLIC_DEPS grapple_plant_core grapple_bus grapple_participant_options grapple_participant_profile
  PRIVATE_DEPS grapple_participant_convert grapple_participant_one_writer grapple_participant_heartbeat spdlog::spdlog fmt::fmt)
grapple_executable(grapple-plant SOURCES main.cpp DEPS grapple_plant_node grapple_participant_cli nlohmann_json::nlohmann_json)

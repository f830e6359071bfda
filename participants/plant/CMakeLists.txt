# grapple-plant: the participant library (conversions, command checks, digest, loop) and a thin main.
grapple_library(grapple_plant_node
  SOURCES plant_node.cpp
  PUBLIC_DEPS grapple_plant grapple_bus grapple_scenario grapple_participant_options grapple_participant_profile grapple_mission_log
  PRIVATE_DEPS grapple_participant_convert grapple_participant_one_writer spdlog::spdlog fmt::fmt)
target_include_directories(grapple_plant_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
grapple_executable(grapple-plant SOURCES main.cpp DEPS grapple_plant_node grapple_participant_cli nlohmann_json::nlohmann_json)

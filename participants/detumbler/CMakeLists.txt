# grapple-detumbler: the participant library (bus <-> planners/detumble: conversions, one plan
# per capture, the loop) and a thin main.
grapple_library(grapple_detumbler_node
  SOURCES detumbler_node.cpp
  PUBLIC_DEPS grapple_detumble grapple_scenario grapple_model grapple_bus grapple_participant_options
  PRIVATE_DEPS grapple_participant_convert grapple_participant_one_writer fmt::fmt)
target_include_directories(grapple_detumbler_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
grapple_executable(grapple-detumbler SOURCES main.cpp DEPS grapple_detumbler_node grapple_participant_cli)

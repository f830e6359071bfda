# grapple-detumbler: the bus-free answers (detumbler_core: conversions, one plan per capture;
# grapple-analyze mission runs it in one process), the participant library (the loop on the
# bus) and a thin main.
grapple_library(grapple_detumbler_core
  SOURCES detumbler_core.cpp
  PUBLIC_DEPS grapple_detumble grapple_scenario grapple_model grapple_messages
  PRIVATE_DEPS grapple_participant_convert fmt::fmt)
target_include_directories(grapple_detumbler_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
grapple_library(grapple_detumbler_node
  SOURCES detumbler_node.cpp
  PUBLIC_DEPS grapple_detumbler_core grapple_bus grapple_participant_options
  PRIVATE_DEPS grapple_participant_convert grapple_participant_one_writer grapple_participant_heartbeat fmt::fmt)
grapple_executable(grapple-detumbler SOURCES main.cpp DEPS grapple_detumbler_node grapple_participant_cli)

# grapple-controller: the participant library (phase machine, checks, loop) and a thin main.
grapple_library(grapple_controller_node
  SOURCES controller_node.cpp
  PUBLIC_DEPS grapple_control grapple_capture grapple_detumble grapple_bus grapple_scenario
              grapple_participant_convert grapple_participant_profile
  PRIVATE_DEPS grapple_participant_one_writer fmt::fmt)
target_include_directories(grapple_controller_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
grapple_executable(grapple-controller SOURCES main.cpp DEPS grapple_controller_node grapple_participant_cli)

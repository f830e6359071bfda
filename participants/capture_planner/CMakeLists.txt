# grapple-capture-planner: the bus-free decisions (capture_planner_core: conversions, when to
# plan and re-plan; grapple-analyze mission runs it in one process), the participant library
# (the loop on the bus) and a thin main.
grapple_library(grapple_capture_planner_core
  SOURCES capture_planner_core.cpp
  PUBLIC_DEPS grapple_capture grapple_scenario grapple_messages
  PRIVATE_DEPS grapple_participant_convert fmt::fmt)
target_include_directories(grapple_capture_planner_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
grapple_library(grapple_capture_planner_node
  SOURCES capture_planner_node.cpp
  PUBLIC_DEPS grapple_capture_planner_core grapple_bus grapple_participant_options
  PRIVATE_DEPS grapple_participant_convert grapple_participant_one_writer grapple_participant_heartbeat fmt::fmt)
grapple_executable(grapple-capture-planner SOURCES main.cpp DEPS grapple_capture_planner_node grapple_participant_cli)

# grapple-capture-planner: the participant library (bus <-> planners/capture: conversions, when
# to re-plan, the loop) and a thin main.
grapple_library(grapple_capture_planner_node
  SOURCES capture_planner_node.cpp
  PUBLIC_DEPS grapple_capture grapple_scenario grapple_bus grapple_participant_options
  PRIVATE_DEPS grapple_participant_convert grapple_participant_one_writer fmt::fmt)
target_include_directories(grapple_capture_planner_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
grapple_executable(grapple-capture-planner SOURCES main.cpp DEPS grapple_capture_planner_node grapple_participant_cli)

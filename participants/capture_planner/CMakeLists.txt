# grapple-capture-planner: thin main + the node (bus <-> planners/capture).
grapple_executable(grapple-capture-planner
  SOURCES main.cpp capture_planner_node.cpp
  DEPS grapple_capture grapple_scenario grapple_bus grapple_participant_cli grapple_participant_convert grapple_participant_one_writer fmt::fmt)

# grapple-detumbler: thin main + the node (bus <-> planners/detumble).
grapple_executable(grapple-detumbler
  SOURCES main.cpp detumbler_node.cpp
  DEPS grapple_detumble grapple_scenario grapple_model grapple_bus grapple_participant_cli grapple_participant_convert grapple_participant_one_writer fmt::fmt)

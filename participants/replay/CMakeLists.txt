# grapple-replay: a logged run published back onto the bus (docs/replay.md).
grapple_library(grapple_replay_node
  SOURCES replay_node.cpp
  PUBLIC_DEPS grapple_bus grapple_introspect grapple_mission_log
  PRIVATE_DEPS fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(grapple_replay_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
grapple_executable(grapple-replay SOURCES main.cpp DEPS grapple_replay_node grapple_participant_cli)

# grapple-logger: the node library (SQLite store, seq accounting, bus loop) and a thin main.
grapple_library(grapple_logger_node
  SOURCES log_store.cpp seq_tracker.cpp logger_node.cpp
  PUBLIC_DEPS grapple_bus grapple_participant_options grapple_introspect SQLite::SQLite3
  PRIVATE_DEPS grapple_scenario grapple_participant_heartbeat)
target_include_directories(grapple_logger_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(grapple_logger_node PRIVATE GRAPPLE_VERSION="${PROJECT_VERSION}")
grapple_executable(grapple-logger SOURCES main.cpp DEPS grapple_logger_node grapple_participant_cli)

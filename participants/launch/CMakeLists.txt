# A child process with its output read back (process.hpp; no bus): the launcher's participants
# and grapple-campaign's runs.
grapple_library(grapple_process SOURCES process.cpp)
target_include_directories(grapple_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# grapple-launch: the launcher library (processes, bus observer, summary) and a thin main.
grapple_library(grapple_launch
  SOURCES launch.cpp observer.cpp faults.cpp cpu_placement.cpp
  PUBLIC_DEPS grapple_process grapple_bus grapple_mission_log grapple_scenario grapple_model grapple_detumble grapple_control
              grapple_participant_cli grapple_participant_convert
  PRIVATE_DEPS fmt::fmt nlohmann_json::nlohmann_json grapple_introspect SQLite::SQLite3)
target_include_directories(grapple_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
grapple_executable(grapple-launch SOURCES main.cpp DEPS grapple_launch grapple_participant_cli)

# grapple_mission_log: a mission as its samples tell it, without DDS. The launcher feeds it the
# events and plans it takes off the bus and the states of the SQLite log; grapple-analyze report
# feeds it everything from a log alone. One home for the summary's measurements (mission.md
# "Mission summary JSON"), so the launcher's summary and the report cannot disagree.
grapple_library(grapple_mission_log
  SOURCES src/log_file.cpp src/mission_observer.cpp src/state_digest.cpp
  PUBLIC_DEPS grapple_introspect grapple_scenario grapple_model grapple_detumble grapple_control grapple_mission
              grapple_participant_convert nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt SQLite::SQLite3)

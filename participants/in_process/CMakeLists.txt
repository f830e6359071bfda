# The mission in one process (grapple-analyze mission, the campaign runner): the participants'
# bus-free cores stepped in the lockstep protocol. No DDS library is linked.
grapple_library(grapple_mission_run
  SOURCES mission_run.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS grapple_plant_core grapple_capture_planner_core grapple_detumbler_core grapple_controller_core
               grapple_mission grapple_mission_log grapple_scenario spdlog::spdlog fmt::fmt)
target_include_directories(grapple_mission_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

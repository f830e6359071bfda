# The mission as a library (issue 12; docs/architecture.md "mission"): the phase vocabulary, the
# phase machine with its control laws, the capture plan's interpolation and the mission's
# measured figures with their summary keys, on project types. No DDS, no clock, no wire types:
# grapple-controller, grapple-launch and grapple-analyze convert their messages and call it.

# The phase enum and names, header only: the bus carries them (bus/messages.hpp).
add_library(grapple_mission_phase INTERFACE)
target_include_directories(grapple_mission_phase INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

grapple_library(grapple_mission
  SOURCES src/controller.cpp src/joint_plan.cpp src/measures.cpp src/summary_keys.cpp
  PUBLIC_DEPS grapple_mission_phase grapple_control grapple_capture grapple_detumble grapple_scenario grapple_model
              nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)

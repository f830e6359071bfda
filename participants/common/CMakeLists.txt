# The flags and exit-code handling every participant main shares.
grapple_library(grapple_participant_cli
  SOURCES src/cli.cpp
  PUBLIC_DEPS grapple_bus grapple_number_flags CLI11::CLI11)

# The per-step wall-time profile of a participant's loop (header only).
add_library(grapple_participant_profile INTERFACE)
target_include_directories(grapple_participant_profile INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(grapple_participant_profile INTERFACE fmt::fmt)

# Message <-> model conversions shared by the participants (robot state, vectors, quaternions).
grapple_library(grapple_participant_convert
  SOURCES src/convert.cpp src/mission_convert.cpp
  PUBLIC_DEPS grapple_messages grapple_model grapple_detumble grapple_mission Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)

# The one writer of a topic a participant takes samples from; strangers refused (one_writer.hpp).
grapple_library(grapple_participant_one_writer
  SOURCES src/one_writer.cpp
  PUBLIC_DEPS grapple_bus
  PRIVATE_DEPS fmt::fmt)

# The options every participant takes from the common flags (node_options.hpp, header only).
add_library(grapple_participant_options INTERFACE)
target_include_directories(grapple_participant_options INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(grapple_participant_options INTERFACE grapple_bus)

# A participant's sign of life on grapple/heartbeat, sent from its own loop (heartbeat.hpp).
grapple_library(grapple_participant_heartbeat
  SOURCES src/heartbeat.cpp
  PUBLIC_DEPS grapple_bus)

# Number flag checks that refuse nan and inf and say what they want (number_flags.hpp, header
# only; no bus: grapple-analyze and grapple-campaign take it too).
add_library(grapple_number_flags INTERFACE)
target_include_directories(grapple_number_flags INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(grapple_number_flags INTERFACE CLI11::CLI11)

# The flags and exit-code handling every participant main shares.
grapple_library(grapple_participant_cli
  SOURCES src/cli.cpp
  PUBLIC_DEPS grapple_bus CLI11::CLI11)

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

# The flags and exit-code handling every participant main shares.
grapple_library(grapple_participant_cli
  SOURCES src/cli.cpp
  PUBLIC_DEPS grapple_bus CLI11::CLI11)

# The mission library without DDS: plan interpolation, the phase machine, the measures.
grapple_test(grapple_mission_test
  SOURCES mission_test.cpp
  DEPS grapple_mission grapple_scenario)

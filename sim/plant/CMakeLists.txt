# grapple_plant: the Bullet world of the mission (no DDS; the participant wires it).
grapple_library(grapple_plant
  SOURCES
    src/plant.cpp
    src/impact_experiment.cpp
  PUBLIC_DEPS grapple_scenario grapple_contact grapple_model Eigen3::Eigen
  PRIVATE_DEPS grapple_bullet Grapple::Bullet)

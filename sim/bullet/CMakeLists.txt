grapple_library(grapple_bullet
  SOURCES src/multibody.cpp
  PUBLIC_DEPS grapple_model Grapple::Bullet Eigen3::Eigen)

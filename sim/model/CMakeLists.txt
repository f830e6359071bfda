grapple_library(grapple_model
  SOURCES src/model.cpp src/urdf.cpp src/algorithms.cpp src/ik.cpp src/euler_zyx.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS Grapple::urdfdom fmt::fmt)

grapple_test(grapple_bullet_test
  SOURCES multibody_test.cpp
  DEPS grapple_bullet grapple_model)
target_include_directories(grapple_bullet_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../model)

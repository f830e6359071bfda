grapple_test(grapple_plant_test
  SOURCES plant_test.cpp
  DEPS grapple_plant grapple_scenario grapple_contact grapple_model
  TIMEOUT 300)

grapple_benchmark(grapple_plant_bench
  SOURCES plant_bench.cpp
  DEPS grapple_plant grapple_scenario)

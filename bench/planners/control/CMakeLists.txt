grapple_benchmark(grapple_control_bench
  SOURCES control_bench.cpp
  DEPS grapple_control grapple_detumble grapple_scenario)

grapple_benchmark(grapple_capture_bench
  SOURCES capture_bench.cpp
  DEPS grapple_capture grapple_scenario)

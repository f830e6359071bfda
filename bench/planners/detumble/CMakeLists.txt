grapple_benchmark(grapple_detumble_bench
  SOURCES detumble_bench.cpp
  DEPS grapple_detumble)

grapple_benchmark(grapple_model_bench
  SOURCES model_bench.cpp
  DEPS grapple_model)

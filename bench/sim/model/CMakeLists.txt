grapple_benchmark(grapple_model_bench
  SOURCES model_bench.cpp
  DEPS grapple_model)
if(TARGET grapple_bullet)
  grapple_benchmark(grapple_bullet_bench
    SOURCES bullet_bench.cpp
    DEPS grapple_bullet grapple_model)
endif()

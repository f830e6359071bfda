grapple_benchmark(grapple_detumble_bench
  SOURCES detumble_bench.cpp
  DEPS grapple_detumble)

# Not a benchmark: prints converged_iteration, T and cost per seed (docs/detumble.md).
grapple_executable(grapple_detumble_convergence
  SOURCES convergence_study.cpp
  DEPS grapple_detumble)

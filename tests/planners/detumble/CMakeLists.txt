grapple_test(grapple_detumble_test
  SOURCES
    bezier_test.cpp
    torque_check_test.cpp
    duration_test.cpp
    pso_test.cpp
    workspace_test.cpp
  DEPS grapple_detumble grapple_scenario grapple_model
  TIMEOUT 300)

# Replaces the global operator new, hence its own executable.
grapple_test(grapple_detumble_alloc_test
  SOURCES alloc_test.cpp
  DEPS grapple_detumble)

# The participant, multi-process (own domain and run id; the test publishes the capture event).
if(TARGET grapple-detumbler)
  grapple_test(grapple_detumbler_node_test
    SOURCES node_test.cpp
    DEPS grapple_detumble grapple_scenario grapple_model grapple_bus grapple_test_support
    TIMEOUT 300
    LABELS bus)
  add_dependencies(grapple_detumbler_node_test grapple-detumbler)
endif()

# Reproducibility: the same solves printed by the library as built (AVX2 clones of the hot loops)
# and by the same sources built for the x86-64 baseline only; the test compares the two outputs.
grapple_executable(grapple-detumble-repro
  SOURCES repro_main.cpp
  DEPS grapple_detumble)
get_target_property(_detumble_sources grapple_detumble SOURCES)
get_target_property(_detumble_dir grapple_detumble SOURCE_DIR)
list(TRANSFORM _detumble_sources PREPEND "${_detumble_dir}/")
grapple_executable(grapple-detumble-repro-baseline
  SOURCES repro_main.cpp ${_detumble_sources}
  DEPS grapple_model grapple_scenario Eigen3::Eigen)
target_include_directories(grapple-detumble-repro-baseline PRIVATE ${_detumble_dir}/include)
target_compile_definitions(grapple-detumble-repro-baseline PRIVATE GRAPPLE_NO_SIMD_CLONES)
grapple_test(grapple_detumble_repro_test
  SOURCES repro_test.cpp
  DEPS grapple_test_support)
add_dependencies(grapple_detumble_repro_test grapple-detumble-repro grapple-detumble-repro-baseline)

# Runs the grapple-analyze binary (participants/analyze).
if(TARGET grapple-analyze)
  grapple_test(grapple_analyze_detumble_test
    SOURCES analyze_detumble_test.cpp
    DEPS grapple_detumble nlohmann_json::nlohmann_json grapple_test_support
    TIMEOUT 120)
  add_dependencies(grapple_analyze_detumble_test grapple-analyze)
endif()

# Conformance suite (style.md 5): one set of multi-process tests, run for every
# (writer vendor, reader vendor) pair; grapple-bus-probe is the other process.
add_library(grapple_bus_testing STATIC samples.cpp)
target_include_directories(grapple_bus_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(grapple_bus_testing PUBLIC grapple_bus)
grapple_warnings(grapple_bus_testing)

grapple_executable(grapple-bus-probe SOURCES probe.cpp DEPS grapple_bus_testing CLI11::CLI11 fmt::fmt)

grapple_test(grapple_bus_conformance_test
  SOURCES conformance_test.cpp
  DEPS grapple_bus_testing grapple_test_support fmt::fmt
  TIMEOUT 90
  LABELS bus)
add_dependencies(grapple_bus_conformance_test grapple-bus-probe)
add_dependencies(grapple_bus_conformance_test grapple-bus-demo)

# WaitSet conformance, the 4 vendor pairs, writers in-process. Counts allocations (own binary).
grapple_test(grapple_bus_waitset_test
  SOURCES waitset_test.cpp
  DEPS grapple_bus_testing grapple_test_support grapple_test_alloc_counter
  TIMEOUT 90
  LABELS bus)

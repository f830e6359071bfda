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

# A hostile peer writing malformed samples on every topic (issue 14), and the test that feeds
# them to the logger's readers (every topic) and the plant's command reader, on both vendors.
grapple_executable(grapple-test-payload-fuzzer SOURCES payload_fuzzer.cpp DEPS grapple_bus grapple_idl_fastdds CLI11::CLI11)
if(TARGET grapple-plant AND TARGET grapple-logger)
  grapple_test(grapple_bus_payload_fuzz_test
    SOURCES payload_fuzz_test.cpp
    DEPS grapple_test_support nlohmann_json::nlohmann_json
    TIMEOUT 120
    LABELS bus)
  add_dependencies(grapple_bus_payload_fuzz_test grapple-test-payload-fuzzer grapple-plant grapple-logger)
endif()

# DDS Security set-up in one process: make-security.sh, the bus's missing-file errors, the
# printed configuration (docs/security.md). The secured missions: tests/participants/launch.
grapple_test(grapple_bus_security_test
  SOURCES security_test.cpp
  DEPS grapple_bus grapple_test_support
  TIMEOUT 60)

# grapple-logger: the SQLite store and seq accounting without DDS, the logger as a process
# against a deterministic test publisher (both vendors, mixed pairs), and the throughput bench.
grapple_test(grapple_logger_store_test
  SOURCES log_store_test.cpp
  DEPS grapple_logger_node grapple_test_support SQLite::SQLite3)

grapple_executable(grapple-test-logger-publisher
  SOURCES test_publisher.cpp
  DEPS grapple_bus grapple_introspect CLI11::CLI11)
target_include_directories(grapple-test-logger-publisher PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

grapple_test(grapple_logger_process_test
  SOURCES logger_process_test.cpp
  DEPS grapple_introspect grapple_test_support SQLite::SQLite3
  TIMEOUT 120
  LABELS dds)
target_include_directories(grapple_logger_process_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(grapple_logger_process_test grapple-logger grapple-test-logger-publisher)

# Not a test: prints samples/s of the store path against the JSON-only baseline (docs/logger.md).
grapple_executable(grapple-logger-bench
  SOURCES logger_bench.cpp
  DEPS grapple_logger_node)
target_include_directories(grapple-logger-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

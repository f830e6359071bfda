# Shared test helpers: child processes, per-test DDS domain and run ids, and the allocation
# counter. The malloc interposer is an OBJECT library so its object is linked into every test
# executable that lists it (a static-library member would only be pulled in when referenced).
grapple_library(grapple_test_support
  SOURCES src/child_process.cpp src/test_ids.cpp src/run_command.cpp src/idl_schema.cpp src/security_files.cpp
  PRIVATE_DEPS GTest::gtest)
target_compile_definitions(grapple_test_support PRIVATE GRAPPLE_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                        GRAPPLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_library(grapple_test_alloc_counter OBJECT src/alloc_counter.cpp)
target_include_directories(grapple_test_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
grapple_warnings(grapple_test_alloc_counter)

# Helpers for one-target-per-component (style.md 11): listed sources, warnings on our code only.
include(GoogleTest)

function(grapple_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)
endfunction()

# grapple_library(NAME SOURCES a.cpp ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# Public headers live in <component>/include/grapple/...; the include dir is added PUBLIC.
function(grapple_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  grapple_warnings(${name})
endfunction()

# grapple_executable(NAME SOURCES ... DEPS ...)
function(grapple_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  grapple_warnings(${name})
endfunction()

# grapple_test(NAME SOURCES ... DEPS ... [TIMEOUT s] [LABELS ...] [SERIAL])
# GoogleTest cases are discovered before the test run (not at build time) so a build never
# runs DDS code. Each case is its own ctest entry. SERIAL: ctest runs its cases alone (real-time
# runs that must not share the machine with the rest of the suite).
function(grapple_test name)
  cmake_parse_arguments(ARG "SERIAL" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  set(serial FALSE)
  if(ARG_SERIAL)
    set(serial TRUE)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    GRAPPLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRAPPLE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  grapple_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}" RUN_SERIAL ${serial})
endfunction()

# grapple_benchmark(NAME SOURCES ... DEPS ...)
function(grapple_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE GRAPPLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  grapple_warnings(${name})
endfunction()

cmake_minimum_required(VERSION 3.25)
project(grapple VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Every executable lands in one folder so scripts, tests and the launcher find each other.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(GRAPPLE_BUILD_TESTS "Build the test suite" ON)
option(GRAPPLE_BUILD_BENCH "Build the benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GrappleDeps)
include(GrappleTargets)

enable_testing()

# Components, in dependency order. One CMake target per component (see each folder).
set(GRAPPLE_COMPONENTS
  idl
  bus
  sim/model
  sim/contact
  sim/scenario
  sim/bullet
  sim/plant
  planners/capture
  planners/detumble
  planners/control
  planners/mission
  participants
  monitor
  tools)
foreach(dir IN LISTS GRAPPLE_COMPONENTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(GRAPPLE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(GRAPPLE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# grapple_introspect: message <-> JSON/YAML, --field selection, rate statistics. No DDS: it only
# needs the message and topic headers of bus/, so the logger and tools can use it freely.
grapple_library(grapple_introspect
  SOURCES
    src/json.cpp
    src/yaml.cpp
    src/field.cpp
    src/rate.cpp
    src/topic_table.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json grapple_mission_phase)
target_include_directories(grapple_introspect PUBLIC ${PROJECT_SOURCE_DIR}/bus/include)

# grapple_monitor: the CLI's logic. Only src/run.cpp touches the bus; the rest (flags, loops,
# list/info formatting) is tested without DDS.
grapple_library(grapple_monitor
  SOURCES
    src/options.cpp
    src/loops.cpp
    src/format.cpp
    src/run.cpp
  PUBLIC_DEPS grapple_introspect
  PRIVATE_DEPS CLI11::CLI11 grapple_number_flags fmt::fmt)

if(TARGET grapple_bus)
  target_link_libraries(grapple_monitor PUBLIC grapple_bus)
  grapple_executable(grapple-monitor SOURCES main.cpp DEPS grapple_monitor)
else()
  message(STATUS "grapple-monitor: grapple_bus not defined yet, executable skipped")
endif()

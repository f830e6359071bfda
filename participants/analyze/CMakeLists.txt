# grapple-analyze: offline studies on the libraries, no DDS (mission.md "Command line").
# main.cpp only wires; each subcommand lives in <name>_command.cpp with its logic in libraries.
grapple_executable(grapple-analyze
  SOURCES main.cpp impact_flags.cpp
  DEPS CLI11::CLI11 grapple_number_flags nlohmann_json::nlohmann_json fmt::fmt grapple_scenario grapple_contact)

# One line per subcommand: its source file, then the libraries it needs.
function(grapple_analyze_command source)
  target_sources(grapple-analyze PRIVATE ${source})
  target_link_libraries(grapple-analyze PRIVATE ${ARGN})
endfunction()
grapple_analyze_command(iem_command.cpp grapple_scenario grapple_contact grapple_model)
grapple_analyze_command(impact_command.cpp grapple_plant grapple_scenario grapple_contact)
grapple_analyze_command(detumble_command.cpp grapple_scenario grapple_detumble)
grapple_analyze_command(capture_command.cpp grapple_capture grapple_scenario)
grapple_analyze_command(mission_command.cpp grapple_mission_run grapple_mission grapple_scenario)

# Figures by gnuplot from data files kept beside them (the report's and the campaign report's).
grapple_library(grapple_gnuplot
  SOURCES gnuplot.cpp
  PRIVATE_DEPS fmt::fmt)
target_include_directories(grapple_gnuplot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# The report: a library (tests read a log through it) and its subcommand.
grapple_library(grapple_report
  SOURCES report_data.cpp report_figures.cpp report_pages.cpp
  PUBLIC_DEPS grapple_mission_log grapple_scenario grapple_contact nlohmann_json::nlohmann_json
  PRIVATE_DEPS grapple_gnuplot fmt::fmt)
target_include_directories(grapple_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
grapple_analyze_command(report_command.cpp grapple_report)

#pragma once
// The subcommands of grapple-analyze. Each add*Command (defined in <name>_command.cpp) adds
// its subcommand with flags and a callback to the app. A callback prints its result (with
// --json: exactly one JSON object on stdout) and throws std::exception on bad input; main
// turns that into one line on stderr and a non-zero exit. Declared here ahead of their files
// so adding one is a line in main.cpp and a line in CMakeLists.txt.

#include <CLI/CLI.hpp>

namespace grapple::analyze {

void addIemCommand(CLI::App& app);       // iem_command.cpp
void addImpactCommand(CLI::App& app);    // impact_command.cpp
void addCaptureCommand(CLI::App& app);   // capture_command.cpp
void addDetumbleCommand(CLI::App& app);  // detumble_command.cpp
void addReportCommand(CLI::App& app);    // report_command.cpp
void addMissionCommand(CLI::App& app);   // mission_command.cpp

}  // namespace grapple::analyze

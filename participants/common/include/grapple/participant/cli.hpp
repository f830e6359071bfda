// The flags every participant shares (mission.md "Command line") and the one way a participant
// main turns errors into exit codes: bad flags -> "<program>: <message>" on stderr, exit 2;
// a set-up or run failure -> "<program>: error: <message>", exit 1.
#pragma once

#include <CLI/CLI.hpp>

#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "grapple/bus/bus.hpp"

namespace grapple::participant {

// Adds --scenario (required), --dds, --domain, --run-id, --realtime and --wait-s to `app`,
// writing into any options struct with the fields scenario, domain, run_id, realtime, wait_s.
// The vendor is resolved by parse() below (flag, else $GRAPPLE_DDS, else cyclonedds).
template <class Options>
void addCommonFlags(CLI::App& app, Options& o, std::string& dds, const std::string& realtime_help,
                    const std::string& wait_help) {
  app.add_option("--scenario", o.scenario, "Scenario YAML file")->required();
  app.add_option("--dds", dds, "cyclonedds | fastdds (default: $GRAPPLE_DDS, else cyclonedds)");
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--run-id", o.run_id, "run id (DDS partition): keeps concurrent runs apart")
      ->check([](const std::string& v) { return grapple::bus::runIdProblem(v); });
  app.add_option("--realtime", o.realtime, realtime_help)->check(CLI::PositiveNumber);
  app.add_option("--wait-s", o.wait_s, wait_help)->check(CLI::NonNegativeNumber);
}

// Parses argv and resolves `dds` into `vendor`. Returns std::nullopt on success, else the exit
// code to return from main (0 for --help, 2 for a bad flag or vendor, message already printed).
std::optional<int> parse(CLI::App& app, int argc, char** argv, const char* program,
                         const std::string& dds, bus::Vendor& vendor);

// Runs `body` (returns the exit code); an exception becomes "<program>: error: ..." and exit 1.
int run(const char* program, const std::function<int()>& body);

// SIGINT/SIGTERM/SIGHUP set the returned flag (a participant loop polls it).
std::atomic<bool>& installStopHandlers();


}  // namespace grapple::participant

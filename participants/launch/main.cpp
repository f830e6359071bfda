// grapple-launch SCENARIO [--dds V] [--dds-of NAME=V,...] [--domain N] [--run-id ID] [--log FILE]
//   [--realtime X] [--json]: every participant as its own process (mission.md "Command line").
// Bad flags -> one line on stderr, exit 2; set-up errors -> one line, exit 1; the mission's
// outcome -> exit 0 only on STABILIZED (130 when interrupted).
#include <CLI/CLI.hpp>

#include <cstdlib>

#include "grapple/bus/bus.hpp"
#include "grapple/participant/cli.hpp"
#include "launch.hpp"

int main(int argc, char** argv) {
  namespace gl = grapple::launch;
  CLI::App app{"grapple-launch: run a mission, one process per participant"};
  gl::LaunchOptions o;
  std::string dds, dds_of, without;
  app.add_option("scenario", o.scenario, "Scenario YAML file")->required();
  app.add_option("--dds", dds, "cyclonedds | fastdds for every participant (default: $GRAPPLE_DDS, else cyclonedds)");
  app.add_option("--dds-of", dds_of, "per participant, e.g. plant=fastdds,logger=cyclonedds");
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--run-id", o.run_id, "run id (DDS partition; default: unique per launch)")
      ->check([](const std::string& v) { return grapple::bus::runIdProblem(v); });
  app.add_option("--log", o.log, "SQLite log file (default: <scenario name>-<run id>.sqlite)");
  app.add_option("--realtime", o.realtime, "pace at X times wall clock (default: lockstep)")->check(CLI::PositiveNumber);
  app.add_flag("--json", o.json, "print the summary as one JSON object on the last line of stdout");
  app.add_option("--bin-dir", o.bin_dir, "where the participant executables are (default: beside grapple-launch)");
  app.add_option("--timeout", o.timeout_s, "wall-clock limit [s] (default: from the scenario's end time)")
      ->check(CLI::PositiveNumber);
  app.add_option("--stall-timeout", o.stall_s,
                 "end the run when the mission makes no progress for this wall time [s] (default 10, or 5 / realtime)")
      ->check(CLI::PositiveNumber);
  app.add_option("--off-path-nice", o.off_path_nice,
                 "nice increment of the logger, capture planner and detumbler, which the lockstep step does not "
                 "wait for (default 10; 0: none)")
      ->check(CLI::Range(0, 19));
  app.add_option("--without", without, "participants not to start, comma-separated (debugging)");
  grapple::bus::Vendor vendor{};
  if (const auto code = grapple::participant::parse(app, argc, argv, "grapple-launch", dds, vendor)) return *code;
  return grapple::participant::run("grapple-launch", [&] {
    o.dds = std::string(grapple::bus::vendorName(vendor));
    if (!dds_of.empty()) o.dds_of = gl::parseDdsOf(dds_of);
    std::size_t pos = 0;
    while (!without.empty() && pos <= without.size()) {
      const std::size_t c = without.find(',', pos);
      o.without.push_back(without.substr(pos, c == std::string::npos ? std::string::npos : c - pos));
      if (c == std::string::npos) break;
      pos = c + 1;
    }
    return gl::run(o);
  });
}

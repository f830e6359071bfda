// grapple-plant: the Bullet plant on the bus (mission.md "Participants"). Flags, then
// plant_node::run. Bad flags -> one line on stderr, exit 2; a set-up or run failure (no command
// in lockstep, bus error, bad scenario) -> one line on stderr, exit 1.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "plant_node.hpp"

int main(int argc, char** argv) {
  namespace pn = grapple::plant_node;
  CLI::App app{"grapple-plant: the Bullet plant (robot, target, contact, latch) on the bus"};
  pn::NodeOptions o;
  std::string dds;
  app.add_option("--scenario", o.scenario, "Scenario YAML file")->required();
  app.add_option("--dds", dds, "cyclonedds | fastdds (default: $GRAPPLE_DDS, else cyclonedds)");
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--run-id", o.run_id, "run id (DDS partition)");
  app.add_option("--realtime", o.realtime, "pace at X times wall clock (default: lockstep)")->check(CLI::PositiveNumber);
  app.add_option("--end-time", o.end_time_s, "end of the run [s sim] (default: the scenario's sim.end_time_s)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--wait-s", o.wait_s, "lockstep: how long to wait for a command (and a command writer) [s]")
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
    o.vendor = dds.empty() ? grapple::bus::defaultVendor() : grapple::bus::parseVendor(dds);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "grapple-plant: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-plant: %s\n", e.what());
    return 2;
  }
  try {
    const pn::RunSummary s = pn::run(o);
    std::printf("grapple-plant: steps %llu, sim time %.6f s, digest %s, rejected commands %llu%s\n",
                static_cast<unsigned long long>(s.steps), s.sim_time_s, s.digest.c_str(),
                static_cast<unsigned long long>(s.rejected_commands), s.safe ? ", SAFE" : "");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-plant: error: %s\n", e.what());
    return 1;
  }
}

// grapple-plant: the Bullet plant on the bus (mission.md "Participants"). Flags, then
// plant_node::run. Bad flags -> one line on stderr, exit 2; a set-up or run failure (no command
// in lockstep, bus error, bad scenario) -> one line on stderr, exit 1.
#include <cstdio>

#include "grapple/participant/cli.hpp"
#include "plant_node.hpp"

int main(int argc, char** argv) {
  namespace pn = grapple::plant_node;
  namespace gp = grapple::participant;
  CLI::App app{"grapple-plant: the Bullet plant (robot, target, contact, latch) on the bus"};
  pn::NodeOptions o;
  std::string dds;
  gp::addCommonFlags(app, o, dds, "pace at X times wall clock (default: lockstep)",
                     "lockstep: how long to wait for a command (and a command writer) [s]");
  app.add_option("--end-time", o.end_time_s, "end of the run [s sim] (default: the scenario's sim.end_time_s)")
      ->check(CLI::NonNegativeNumber);
  if (const auto code = gp::parse(app, argc, argv, "grapple-plant", dds, o.vendor)) return *code;
  return gp::run("grapple-plant", [&] {
    const pn::RunSummary s = pn::run(o);
    std::printf("grapple-plant: steps %llu, sim time %.6f s, digest %s, rejected commands %llu%s\n",
                static_cast<unsigned long long>(s.steps), s.sim_time_s, s.digest.c_str(),
                static_cast<unsigned long long>(s.rejected_commands), s.safe ? ", SAFE" : "");
    return 0;
  });
}

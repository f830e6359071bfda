// grapple-plant: the Bullet plant on the bus (mission.md "Participants"). Flags, then
// plant_node::run. Bad flags -> one line on stderr, exit 2; a set-up or run failure (no command
// in lockstep, bus error, bad scenario) -> one line on stderr, exit 1. SIGINT/SIGTERM end the run
// after the current step: summary printed, exit 130. A kEnd command from the controller ends it
// after that step: exit 0.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "grapple/participant/cli.hpp"
#include "plant_node.hpp"

int main(int argc, char** argv) {
  namespace pn = grapple::plant_node;
  namespace gp = grapple::participant;
  CLI::App app{"grapple-plant: the Bullet plant (robot, target, contact, latch) on the bus"};
  pn::NodeOptions o;
  std::string dds;
  bool print_dds_config = false;
  bool json = false;
  gp::addCommonFlags(app, o, dds, print_dds_config, "pace at X times wall clock (default: lockstep)",
                     "lockstep: how long to wait for a command (and a command writer) [s]");
  app.add_option("--end-time", o.end_time_s, "end of the run [s sim] (default: the scenario's sim.end_time_s)")
      ->check(grapple::participant::kNonNegativeNumber);
  app.add_option("--readers", o.state_readers,
                 "wait (up to --wait-s) for this many readers of the state (step_state or robot_state) before step 0")
      ->check(grapple::participant::kPositiveNumber);
  app.add_option("--event-readers", o.event_readers,
                 "wait (up to --wait-s) for this many readers of contact_event before step 0 (default 0)")
      ->check(grapple::participant::kNonNegativeNumber);
  app.add_option("--clock-readers", o.clock_readers,
                 "wait (up to --wait-s) for this many readers of clock before step 0 (default 0)")
      ->check(grapple::participant::kNonNegativeNumber);
  app.add_option("--trace-readers", o.trace_readers,
                 "wait (up to --wait-s) for this many readers of contact_trace before step 0 (default 0)")
      ->check(grapple::participant::kNonNegativeNumber);
  app.add_flag("--json", json, "print the run summary as one JSON object on the last line of stdout");
  app.add_flag("--strict-writers", o.strict_writers,
               "take inputs only from writers announced as their role in this run (grapple-launch sets it)");
  if (const auto code = gp::parse(app, argc, argv, "grapple-plant", dds, o.vendor)) return *code;
  if (const auto code = gp::printDdsConfigIf(print_dds_config, "grapple-plant", o, "plant")) return *code;
  o.stop = &gp::installStopHandlers();
  return gp::run("grapple-plant", [&] {
    const pn::RunSummary s = pn::run(o);
    if (json) {
      nlohmann::json j;
      j["participant"] = "plant";
      j["steps"] = s.steps;
      j["sim_time_s"] = s.sim_time_s;
      j["state_digest"] = s.digest;
      j["rejected_commands"] = s.rejected_commands;
      j["foreign_commands"] = s.foreign_commands;
      j["safe"] = s.safe;
      j["ended_by"] = s.ended_by;
      j["profile"] = nlohmann::json::parse(s.profile.json());
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("grapple-plant: steps %llu, sim time %.6f s, digest %s, rejected commands %llu, foreign commands "
                  "%llu, ended by %s%s\n",
                  static_cast<unsigned long long>(s.steps), s.sim_time_s, s.digest.c_str(),
                  static_cast<unsigned long long>(s.rejected_commands),
                  static_cast<unsigned long long>(s.foreign_commands), s.ended_by.c_str(),
                  s.safe ? ", SAFE" : "");
    }
    // Interrupted (SIGINT/SIGTERM): the summary is printed, the exit code says it was cut short.
    return s.ended_by == "signal" ? 130 : 0;
  });
}

// grapple-controller: the mission controller on the bus (mission.md "Participants", "Phases").
// Flags, then controller_node::run until the mission is over (END command after a terminal
// phase), SIGINT/SIGTERM, or the plant stops. Bad flags -> one line
// on stderr, exit 2; a set-up failure (bad or missing scenario, bus error, no plant within
// --wait-s) -> one line, exit 1; a run that ended ABORTED (bad input state, control fault, a plan
// or event that never came) -> its reason on one line, exit 1.
#include <cstdio>

#include "controller_node.hpp"
#include "grapple/participant/cli.hpp"

int main(int argc, char** argv) {
  namespace cn = grapple::controller_node;
  namespace gp = grapple::participant;
  CLI::App app{"grapple-controller: approach tracking, capture, coordination control (detumbling) on the bus"};
  cn::NodeOptions o;
  std::string dds;
  bool print_dds_config = false;
  gp::addCommonFlags(app, o, dds, print_dds_config, "real time: command from the latest state, never block (default: lockstep)",
                     "longest wait for an input a step needs (plant, state, plan, event) [s]");
  app.add_option("--end-after", o.end_after_terminal_s,
                 "after a terminal phase, command this long [s sim], then end the run with an END "
                 "command (default 0; negative: never, answer every step until stopped)");
  app.add_option("--command-readers", o.command_readers,
                 "wait (up to --wait-s) for this many readers of actuator_command before the first command")
      ->check(grapple::participant::kPositiveNumber);
  app.add_option("--status-readers", o.status_readers,
                 "... and for this many readers of mission_status")
      ->check(grapple::participant::kNonNegativeNumber);
  app.add_flag("--strict-writers", o.strict_writers,
               "take inputs only from writers announced as their role in this run (grapple-launch sets it)");
  if (const auto code = gp::parse(app, argc, argv, "grapple-controller", dds, o.vendor)) return *code;
  if (const auto code = gp::printDdsConfigIf(print_dds_config, "grapple-controller", o, "controller")) return *code;
  std::atomic<bool>& stop = gp::installStopHandlers();
  return gp::run("grapple-controller", [&] {
    const cn::RunSummary s = cn::run(o, stop);
    nlohmann::ordered_json final_json = s.mission;  // the loop's counts and profile join the mission's
    final_json["foreign_samples"] = s.foreign_samples;
    final_json["profile"] = nlohmann::json::parse(s.profile.json());
    std::printf("grapple-controller: final %s\n", final_json.dump().c_str());
    std::fflush(stdout);
    if (s.phase == grapple::msg::Phase::kAborted) {
      std::fprintf(stderr, "grapple-controller: error: ABORTED: %s\n", s.reason.c_str());
      return 1;
    }
    return 0;
  });
}

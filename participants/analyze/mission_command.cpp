// grapple-analyze mission SCENARIO [--json] [--end-time S] [--end-after S] [--no-workspace]
// The whole mission in one process without DDS (issue 17; participants/in_process): the plant,
// capture planner, detumbler and controller cores in the lockstep protocol of grapple-launch,
// the summary with the launcher's keys (mission.md) and, for the same scenario, the same
// state_digest. With --json the summary is the one JSON object on stdout and the participants'
// progress lines go to stderr. Exit code as grapple-launch's: 0 STABILIZED (CAPTURED without a
// detumble phase), 1 otherwise.
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "grapple/mission/summary_keys.hpp"
#include "mission_run.hpp"
#include "grapple/participant/number_flags.hpp"

namespace grapple::analyze {

void addMissionCommand(CLI::App& app) {
  struct Flags {
    in_process::MissionOptions run;
    bool json = false;
  };
  auto f = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand(
      "mission", "the whole mission in one process, without DDS (same lockstep protocol and digest as grapple-launch)");
  cmd->add_option("scenario", f->run.scenario, "scenario YAML")->required();
  cmd->add_flag("--json", f->json, "print the summary as one JSON object (progress lines on stderr)");
  cmd->add_option("--end-time", f->run.end_time_s, "end of the run [s sim] (default: the scenario's sim.end_time_s)")
      ->check(grapple::participant::kNonNegativeNumber);
  cmd->add_option("--end-after", f->run.end_after_terminal_s,
                  "after a terminal phase, command this long [s sim] before ending the run (default 0)")
      ->check(grapple::participant::kNonNegativeNumber);
  cmd->add_flag("--no-workspace", [f](std::int64_t) { f->run.workspace = false; },
                "the detumbler without its IK workspace check (grapple-detumbler --no-workspace)");
  cmd->callback([f] {
    f->run.progress = f->json ? stderr : stdout;
    const in_process::MissionResult r = in_process::runMission(f->run);  // a bad scenario: named, nothing runs
    mission::printSummary(r.summary, f->json);
    if (!r.succeeded) throw CLI::RuntimeError(1);
  });
}

}  // namespace grapple::analyze

#pragma once
// The whole mission in one process, without DDS (issue 17, grapple-analyze mission): the plant,
// capture planner, detumbler and controller cores (each participant's bus-free step protocol:
// plant_core.hpp, capture_planner_core.hpp, detumbler_core.hpp, controller_core.hpp) stepped in
// the lockstep protocol of the distributed run, their samples handed over directly with the
// headers the bus would have stamped. The summary is measured by the launcher's code
// (mission_log::MissionObserver, mission::addMeasuredKeys) from the same samples, so it has the
// launcher's keys and, for the same scenario, the same state_digest: the transport changes
// nothing (tests/participants/in_process).
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

namespace grapple::in_process {

struct MissionOptions {
  std::string scenario;              // the scenario YAML
  double end_time_s = 0.0;           // 0: the scenario's sim.end_time_s (grapple-plant --end-time)
  double end_after_terminal_s = 0.0;  // grapple-controller --end-after (grapple-launch: 0)
  bool workspace = true;             // the detumbler's IK workspace check (grapple-detumbler)
  // Where the participants' progress lines go (plans, phases); the plant's log lines go to
  // stderr as grapple-plant's do.
  std::FILE* progress = stdout;
};

struct MissionResult {
  // scenario, outcome (STABILIZED | CAPTURED | ABORTED | SAFE | TIMEOUT), reason, mode
  // "in-process", sim_time_s, wall_time_s, steps, the measured keys of mission.md, state_digest,
  // the controller's own figures, the plans made and the compute time of each core.
  nlohmann::ordered_json summary;
  // The mission met its goal (mission::succeeded: grapple-launch's exit code 0).
  bool succeeded = false;
};

// Runs the mission to its end. Throws std::exception on a scenario that does not load or a
// plant fault (named).
MissionResult runMission(const MissionOptions& options);

}  // namespace grapple::in_process

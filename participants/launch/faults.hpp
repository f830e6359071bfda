// Fault injection for grapple-launch (issue 14; docs/launch.md "Faults"): what --inject says,
// parsed and checked before anything starts. The launcher fires each fault when the plant's
// clock (grapple/clock) reaches its sim time, and reports what happened in the summary's
// `faults` array.
#pragma once

#include <string>
#include <vector>

namespace grapple::launch {

struct Fault {
  enum class Kind { kKill, kStop };
  Kind kind = Kind::kKill;
  std::string participant;  // one of kParticipants
  double at_s = 0.0;        // sim time at which it fires [s]
  // kill: restart after this wall time [s] (< 0: not restarted, the run ends as after any death);
  // stop: SIGCONT after this wall time [s] (< 0: stays stopped, the launcher ends the run).
  double then_s = -1.0;
  std::string text;  // the fault as written, normalized ("kill controller at 20 restart after 2")
};

// Parses --inject values. Each holds one or more faults separated by ';':
//   kill NAME at T [restart after D]     SIGKILL, optionally started again D s (wall) later
//   stop NAME at T [for D]               SIGSTOP, optionally SIGCONT D s (wall) later
// NAME is a participant (plant, controller, capture-planner, detumbler, logger), T a sim time
// >= 0, D > 0. Throws std::invalid_argument naming the fault and the word that is wrong.
std::vector<Fault> parseFaults(const std::vector<std::string>& specs);

}  // namespace grapple::launch

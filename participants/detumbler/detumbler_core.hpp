#pragma once
// The detumbler's answers without a bus (mission.md "Participants", issue 6): on a capture event
// it builds the detumble problem from the target state at the latch and the scenario's
// estimate and detumble settings, solves it (planners/detumble) and answers with the plan; a
// capture_id already answered gets the cached plan again (same plan_id and content, no
// re-solve). grapple-detumbler (detumbler_node.hpp) feeds it the events it takes off the bus
// and publishes its plans; grapple-analyze mission feeds it the plant core's capture event.

#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>

#include "grapple/bus/messages.hpp"
#include "grapple/detumble/detumble.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::detumbler_node {

// The problem at the latch (pure; tested without a bus): attitude of event.target.pose_I ->
// Z-Y-X Euler angles, its angular velocity in I -> Euler rates, the scenario's estimate and
// detumble settings (detumble/from_scenario.hpp), and with `workspace` the IK hook on the
// robot state and grasp of the event (detumble/workspace.hpp).
detumble::DetumbleProblem problemFromCapture(const scenario::Scenario& s,
                                             const msg::CaptureEvent& event, bool workspace);

// The plan message (control points row-major by angle, start time = capture time).
msg::DetumblePlan planToMsg(const detumble::DetumbleResult& r, std::uint64_t plan_id,
                            const msg::CaptureEvent& event);

class Core {
 public:
  // workspace: the IK workspace check (eq. 27) on the capture configuration. `sc` outlives the core.
  Core(const scenario::Scenario& sc, bool workspace, std::FILE* out = stdout);
  // The plan answering a capture event (a rejected one carries rejected_reason); nullopt when
  // the event cannot be planned for at all (reported on stderr). Prints a line per plan on `out`.
  std::optional<msg::DetumblePlan> onCapture(const msg::CaptureEvent& event);
  std::uint64_t plans() const { return plans_; }              // distinct plans solved
  std::uint64_t republished() const { return republished_; }  // cached plans answered again
  const std::string& lastStatus() const { return last_status_; }

 private:
  const scenario::Scenario& sc_;
  const detumble::PsoOptions options_;
  const bool workspace_;
  std::map<std::uint32_t, msg::DetumblePlan> answered_;  // capture_id -> its plan
  std::uint64_t plans_ = 0, republished_ = 0;
  std::string last_status_;
  std::FILE* out_;
};

}  // namespace grapple::detumbler_node

#pragma once
// The capture planner's decisions without a bus (mission.md "Participants", issue 5): the
// plan from the first robot + target state, and a re-plan (a new plan_id, the same absolute
// capture time) when the end-effector strays from the planned path or the target from its
// prediction by more than the planner options' bounds, at most once per replan_min_interval_s
// (1 / plan_rate_hz), never after the latch or too close to the capture. grapple-capture-planner
// (capture_planner_node.hpp) feeds it the states it takes off the bus and publishes its plans;
// grapple-analyze mission feeds it the plant core's states in one process.

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "grapple/bus/messages.hpp"
#include "grapple/capture/planner.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::capture_node {

capture::TargetMotionState targetStateFromMsg(const msg::TargetState& m);
// The plan message; its header's step and time are those of the state it answers (writer_id
// and seq: the writer stamps them).
msg::CapturePlan planToMsg(const capture::Problem& problem, const capture::PlanResult& result,
                           std::uint64_t plan_id, const msg::Header& answers);

class Core {
 public:
  // Throws scenario / capture errors on a scenario the planner cannot take. `sc` outlives the core.
  explicit Core(const scenario::Scenario& sc, std::FILE* out = stdout);
  // The plant's state of a step (in step order; a step seen already is dropped): the plan it
  // calls for, if any. Prints a line
  // per plan on `out` (and per failure to plan on stderr).
  std::optional<msg::CapturePlan> onState(const msg::StepState& s);
  // The plant's step-0 state as grapple/initial_state keeps it (transient-local). Lockstep
  // flies only the plan that answers step 0 (mission::ControllerOptions), and a lockstep
  // planner is given this state alone (grapple-capture-planner reads no step_state then; the
  // in-process run feeds it step 0's): a planner that joins at step k (a restart) publishes the
  // very plan the first one did, bit for bit. Real time plans from the newest state and
  // ignores it.
  std::optional<msg::CapturePlan> onInitialState(const msg::StepState& s);
  bool hasPlan() const { return have_plan_; }
  // Why no plan can follow any more ("" while one may): the target is latched, or the capture
  // is too close to change the plan.
  const std::string& done() const { return done_; }
  std::uint64_t plans() const { return plans_; }
  std::uint64_t states() const { return states_; }  // robot + target pairs checked for a re-plan
  const std::string& lastStatus() const { return last_status_; }

 private:
  std::optional<msg::CapturePlan> plan(const std::string& why);

  const scenario::Scenario& sc_;
  const capture::PlannerOptions popt_;
  capture::Problem problem_;  // the last plan's (first: the scenario's)
  capture::Planner planner_;
  capture::PlanResult current_;
  std::optional<msg::RobotState> robot_;
  std::optional<msg::TargetState> target_;
  std::optional<std::uint64_t> last_step_;  // the last step taken (re-sends are dropped)
  bool have_plan_ = false;
  double last_plan_sim_s_ = -1e300;
  std::string done_;
  std::uint64_t plans_ = 0, states_ = 0;
  std::string last_status_;
  std::FILE* out_;
};

}  // namespace grapple::capture_node

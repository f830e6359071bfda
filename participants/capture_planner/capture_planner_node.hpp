#pragma once
// grapple-capture-planner on the bus (mission.md "Participants", issue 5): reads robot and
// target state, publishes msg::CapturePlan (reliable, transient-local) from the first
// robot + target state pair, and re-plans (a new plan_id, the same absolute capture time) when
// the end-effector strays from the planned path or the target from its prediction by more
// than the planner options' bounds, at most once per replan_min_interval_s (1 / plan_rate_hz).
// The planner (planners/capture) knows nothing of DDS; capture_planner_core.hpp converts and
// decides when, without a bus; this file is the loop on the bus.

#include <atomic>
#include <cstdint>
#include <string>

#include "grapple/bus/bus.hpp"
#include "grapple/participant/node_options.hpp"
#include "grapple/capture/planner.hpp"
#include "grapple/scenario/scenario.hpp"
#include "capture_planner_core.hpp"  // the bus-free decisions: Core, planToMsg

namespace grapple::capture_node {

struct NodeOptions : participant::CommonOptions {
  // realtime: accepted; the planner is event driven either way. wait_s (60 s): how long to wait
  // for the first robot + target state.
  NodeOptions() { wait_s = 60.0; }
};

struct RunSummary {
  std::uint64_t plans = 0;          // plans published
  std::uint64_t states = 0;         // robot + target pairs evaluated
  std::string last_status;          // status of the last plan's optimized run
  std::uint64_t foreign_samples = 0;  // states refused from a writer other than the run's plant
};


// Blocks until stop becomes true (SIGINT/SIGTERM in main). Throws on set-up failure: bad
// scenario, bus error, no state within wait_s.
RunSummary run(const NodeOptions& options, const std::atomic<bool>& stop);

}  // namespace grapple::capture_node

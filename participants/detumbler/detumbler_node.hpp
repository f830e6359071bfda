#pragma once
// grapple-detumbler on the bus (mission.md "Participants", issue 6): on a capture event
// (transient-local, so an event published before the detumbler started still arrives) it builds
// the detumble problem from the target state at the latch and the scenario's estimate and
// detumble settings, solves it (planners/detumble, no DDS inside) and publishes
// msg::DetumblePlan (reliable, transient-local). A re-sent event with a capture_id already
// answered republishes the cached plan: same plan_id and content, no re-solve (only
// header.seq, the writer's sample counter, advances).

#include <atomic>
#include <cstdint>
#include <map>
#include <string>

#include "grapple/bus/bus.hpp"
#include "grapple/participant/node_options.hpp"
#include "grapple/detumble/detumble.hpp"
#include "grapple/scenario/scenario.hpp"
#include "detumbler_core.hpp"  // the bus-free answers: Core, problemFromCapture, planToMsg

namespace grapple::detumbler_node {

struct NodeOptions : participant::CommonOptions {
  // realtime: accepted; the detumbler is event driven either way. wait_s (3600 s): how long to
  // wait for the first capture event; 0: forever.
  NodeOptions() { wait_s = 3600.0; }
  bool workspace = true;   // the IK workspace check (eq. 27) on the capture configuration
};

struct RunSummary {
  std::uint64_t plans = 0;        // distinct plans solved and published
  std::uint64_t republished = 0;  // cached plans re-sent for repeated capture events
  std::string last_status;
  std::uint64_t foreign_samples = 0;  // capture events refused from a writer other than the run's plant
};

// Blocks until stop becomes true (SIGINT/SIGTERM in main). Throws on set-up failure: bad
// scenario, bus error, no capture event within wait_s.
RunSummary run(const NodeOptions& options, const std::atomic<bool>& stop);

}  // namespace grapple::detumbler_node

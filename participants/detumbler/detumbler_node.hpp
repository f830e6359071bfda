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
#include "grapple/detumble/detumble.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::detumbler_node {

struct NodeOptions {
  std::string scenario;
  bus::Vendor vendor = bus::Vendor::kCycloneDds;
  int domain = 0;
  std::string run_id;
  bus::NetworkOptions net;  // --iface / --peers
  // Take inputs only from writers whose participant announces the expected role in this run
  // (participant/one_writer.hpp; grapple-launch sets it). false: the first writer binds.
  bool strict_writers = false;
  double realtime = 0.0;  // accepted; the detumbler is event driven either way
  double wait_s = 3600.0;  // how long to wait for the first capture event [s wall]; 0: forever
  bool workspace = true;   // the IK workspace check (eq. 27) on the capture configuration
};

struct RunSummary {
  std::uint64_t plans = 0;        // distinct plans solved and published
  std::uint64_t republished = 0;  // cached plans re-sent for repeated capture events
  std::string last_status;
  std::uint64_t foreign_samples = 0;  // capture events refused from a writer other than the run's plant
};

// The problem at the latch (pure; tested without a bus): attitude of event.target.pose_I ->
// Z-Y-X Euler angles, its angular velocity in I -> Euler rates, the scenario's estimate and
// detumble settings (detumble/from_scenario.hpp), and with `workspace` the IK hook on the
// robot state and grasp of the event (detumble/workspace.hpp).
detumble::DetumbleProblem problemFromCapture(const scenario::Scenario& s,
                                             const msg::CaptureEvent& event, bool workspace);

// The plan message (control points row-major by angle, start time = capture time).
msg::DetumblePlan planToMsg(const detumble::DetumbleResult& r, std::uint64_t plan_id,
                            const msg::CaptureEvent& event);

// Blocks until stop becomes true (SIGINT/SIGTERM in main). Throws on set-up failure: bad
// scenario, bus error, no capture event within wait_s.
RunSummary run(const NodeOptions& options, const std::atomic<bool>& stop);

}  // namespace grapple::detumbler_node

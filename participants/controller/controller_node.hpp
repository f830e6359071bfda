#pragma once
// grapple-controller as a library (style.md 3): the message checks and the run loop on the bus
// that main() calls. The phase machine, the laws and the mission's figures are the mission
// library's (grapple/mission/controller.hpp); this converts messages to its inputs and its
// commands to messages (grapple/participant/mission_convert.hpp), and blocks in lockstep on
// what a step needs. docs/controller.md describes the phases, the lockstep rules and the choices.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "grapple/bus/bus.hpp"
#include "grapple/participant/node_options.hpp"
#include "grapple/bus/messages.hpp"
#include "grapple/mission/controller.hpp"
#include "grapple/participant/profile.hpp"
#include "grapple/scenario/scenario.hpp"
#include "controller_core.hpp"  // the bus-free step protocol: the checks, Core

namespace grapple::controller_node {

struct NodeOptions : participant::CommonOptions {
  // realtime > 0: command from the latest state. wait_s (60 s): the longest wall wait for an
  // input a step needs (state, plan, event).
  NodeOptions() { wait_s = 60.0; }
  // After a terminal phase, keep commanding this long [s sim], then answer with an END command
  // (the plant applies it, publishes one more state and exits: docs/plant.md) and stop.
  // Negative: never end the run (answer every step until stopped).
  double end_after_terminal_s = 0.0;
  // Readers of actuator_command (the plant, and a logger) and of mission_status (a launcher, a
  // logger) to wait for before the first command: both topics are volatile or keep only the
  // latest, so a reader that matches late misses the start.
  int command_readers = 1;
  int status_readers = 0;
};

struct RunSummary {
  msg::Phase phase = msg::Phase::kInit;
  std::string reason;
  // mission::Controller::summary() at the end of the run (mission.md key names; the law's own
  // figures, ignored re-plans among them, under "law").
  nlohmann::ordered_json mission;
  // Samples refused from a writer other than the run's one plant, capture planner or detumbler.
  std::uint64_t foreign_samples = 0;
  // Wall time of the step loop: wait (for a step's states and the plans/events it needs),
  // compute (checks and the control law), publish (command and status).
  participant::StepProfile profile;
};

// Runs until stop, or until the plant stops publishing (no state within wait_s after the first
// step). Throws on set-up failure (bad scenario, bus error, no plant within wait_s). A fault
// during the run is ABORTED in the summary (main turns it into exit 1).
RunSummary run(const NodeOptions& options, const std::atomic<bool>& stop);

}  // namespace grapple::controller_node

// grapple-plant as a library (style.md 3): the run loop that main() calls, on the bus, around
// the bus-free step protocol of plant_core.hpp (conversions, command checks, state digest).
// docs/plant.md describes the time stepping and what is published when.
#pragma once

#include "grapple/participant/profile.hpp"
#include <atomic>
#include <cstdint>
#include <string>

#include "grapple/bus/bus.hpp"
#include "grapple/participant/node_options.hpp"
#include "grapple/bus/messages.hpp"
#include "grapple/plant/plant.hpp"
#include "plant_core.hpp"  // the bus-free step protocol: fill*, toActuation, Core

namespace grapple::plant_node {

struct NodeOptions : participant::CommonOptions {
  // wait_s (10 s): lockstep, the longest wait for a command (and for a command writer).
  double end_time_s = 0.0; // 0: scenario sim end
  // Set (by a SIGINT/SIGTERM handler) to end the run cleanly after the current step: the states
  // published so far, the digest and the summary are kept. nullptr: not polled.
  const std::atomic<bool>* stop = nullptr;
  // Readers of the state to wait for (up to wait_s) before step 0: of step_state (the mission's
  // participants) and robot_state (any other controller) together.
  int state_readers = 1;
  // Readers of contact_event to wait for too (0: none). The launcher reads the events but not
  // the states; this makes sure it has discovered the plant before the run (a short lockstep
  // run on mixed vendors could end before Fast DDS and Cyclone discovered each other).
  int event_readers = 0;
  // Readers of clock to wait for too (0: none; the launcher asks for its logger): the clock is
  // volatile like the states, and a logger whose clock reader matched after step 0 missed the
  // first samples (seen: 35 under load).
  int clock_readers = 0;
  // Readers of contact_trace to wait for too (0: none; the launcher asks for its logger). The
  // trace is transient-local, so a reader matching later still gets it, but only while the
  // plant runs: a short run could end before a late logger matched.
  int trace_readers = 0;
};

struct RunSummary {
  std::uint64_t steps = 0;    // control steps published
  double sim_time_s = 0.0;
  std::string digest;         // hex FNV-1a of every robot and target state published
  std::uint64_t rejected_commands = 0;
  // Command samples refused because another DDS writer than the run's controller sent them
  // (bus Reader::lastWriter: the middleware's identity, not header.writer_id). The plant takes
  // commands from the first writer whose command it took, and from another one only once that
  // one has left (a restarted controller) and it is the only writer matched.
  std::uint64_t foreign_commands = 0;
  bool safe = false;          // entered SAFE (watchdog or controller request)
  // "end_time" (sim.end_time_s or --end-time reached), "controller" (a kEnd command) or
  // "signal" (NodeOptions::stop was set).
  std::string ended_by = "end_time";
  // Wall time of the step loop: compute (Bullet steps, measurements, events), publish (the
  // step's states), wait (lockstep: for the step's command; real time: pacing).
  participant::StepProfile profile;
};

// Runs the participant. Throws bus::BusError / scenario::ScenarioError / plant::PlantError on
// set-up problems and std::runtime_error when a lockstep command never comes (exit non-zero).
RunSummary run(const NodeOptions& options);

}  // namespace grapple::plant_node

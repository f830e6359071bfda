#include "capture_planner_node.hpp"
#include "grapple/participant/one_writer.hpp"
#include "grapple/participant/acks.hpp"
#include "grapple/participant/heartbeat.hpp"
#include "grapple/participant/convert.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <thread>

#include "grapple/capture/from_scenario.hpp"

namespace grapple::capture_node {

RunSummary run(const NodeOptions& o, const std::atomic<bool>& stop) {
  const scenario::Scenario sc = scenario::loadScenario(o.scenario);
  Core core(sc);

  auto participant = bus::Participant::open(o.participantOptions("capture-planner"));
  // Lockstep flies only the plan of step 0's state (mission::ControllerOptions): the planner
  // reads grapple/initial_state alone and is off the step path (no state sample to it, no
  // wake-up, each step; docs/performance.md). Real time re-plans from the states as they come.
  const bool realtime = o.realtime > 0;
  auto step_r = realtime ? participant->createReader(bus::kStepState) : nullptr;  // robot + target state of a step
  auto initial_r = participant->createReader(bus::kInitialState);  // step 0's, transient-local
  auto plan_w = participant->createWriter(bus::kCapturePlan);
  participant::Heartbeat heartbeat(*participant, "capture-planner");

  RunSummary summary;
  msg::StepState ss;
  const auto start = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  // One sample per step holds both states (grapple/step_state), taken on a wait-set (the
  // vendor's wait primitive; the 100 ms slices are a deadline for the stop flag, not a poll).
  auto ws = participant->createWaitSet();
  if (step_r) ws->attach(*step_r);
  ws->attach(*initial_r);
  // States from the run's one plant only (RunSummary::foreign_samples).
  participant::OneWriter from_plant(std::string(bus::kStepState.name), "states", "the capture planner", "plant",
                                    o.strict_writers);
  participant::OneWriter from_plant_initial(std::string(bus::kInitialState.name), "initial states",
                                            "the capture planner", "plant", o.strict_writers);
  const auto report = participant::stderrReport("grapple-capture-planner");
  while (!stop) {
    heartbeat.beat();
    const bus::ReadySet ready = ws->wait(std::chrono::milliseconds(100));
    if (!core.hasPlan() && wall() > o.wait_s) {
      throw std::runtime_error(fmt::format("no {} within --wait-s {} s (domain {}, run id '{}')",
                                           realtime ? "step_state" : "initial_state", o.wait_s, o.domain, o.run_id));
    }
    if (ready.empty()) continue;
    // Real time: once no plan can follow (Core::done) the states are still taken, and dropped: a reliable
    // keep-all reader that stops taking fills its history and stops acknowledging, and the
    // plant's writer then blocks. (Closing the reader instead was tried: a Fast DDS plant kept a
    // Cyclone planner's deleted reader matched at times, and blocked 1000 samples later.)
    // Step 0's state first (a planner that joined late plans from it, Core::onInitialState).
    while (initial_r->take(ss, std::chrono::nanoseconds(0))) {
      const bool ours = from_plant_initial.accept(*participant, *initial_r, ss.header.writer_id, report);
      summary.foreign_samples = from_plant.refused() + from_plant_initial.refused();
      if (!ours) continue;
      if (std::optional<msg::CapturePlan> plan = core.onInitialState(ss))
        plan_w->publish(*plan, plan->header.step, plan->header.sim_time_s);
    }
    while (step_r && step_r->take(ss, std::chrono::nanoseconds(0))) {
      const bool ours = from_plant.accept(*participant, *step_r, ss.header.writer_id, report);
      summary.foreign_samples = from_plant.refused() + from_plant_initial.refused();
      if (!ours) continue;
      heartbeat.step(ss.header.step, ss.header.sim_time_s);
      if (std::optional<msg::CapturePlan> plan = core.onState(ss))
        plan_w->publish(*plan, plan->header.step, plan->header.sim_time_s);
    }
  }
  summary.plans = core.plans();
  summary.states = core.states();
  summary.last_status = core.lastStatus();
  participant::waitForAcknowledgments(stop.load(), *plan_w);
  return summary;
}

}  // namespace grapple::capture_node

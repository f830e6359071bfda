#include "detumbler_node.hpp"
#include "grapple/participant/one_writer.hpp"
#include "grapple/participant/acks.hpp"
#include "grapple/participant/heartbeat.hpp"
#include "grapple/participant/convert.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "grapple/detumble/from_scenario.hpp"
#include "grapple/detumble/workspace.hpp"

namespace grapple::detumbler_node {
namespace {

using participant::quat;
using participant::vec;

}  // namespace

RunSummary run(const NodeOptions& o, const std::atomic<bool>& stop) {
  const scenario::Scenario sc = scenario::loadScenario(o.scenario);
  Core core(sc, o.workspace);

  auto participant = bus::Participant::open(o.participantOptions("detumbler"));
  auto event_r = participant->createReader(bus::kCaptureEvent);
  auto plan_w = participant->createWriter(bus::kDetumblePlan);
  participant::Heartbeat heartbeat(*participant, "detumbler");

  RunSummary summary;
  msg::CaptureEvent ev;
  const auto start = std::chrono::steady_clock::now();
  const auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // Capture events from the run's one plant only (RunSummary::foreign_samples).
  participant::OneWriter from_plant(std::string(bus::kCaptureEvent.name), "capture events", "the detumbler", "plant",
                                    o.strict_writers);
  const auto report = participant::stderrReport("grapple-detumbler");
  while (!stop) {
    heartbeat.beat();
    if (!event_r->take(ev, std::chrono::milliseconds(50))) {
      if (core.plans() == 0 && o.wait_s > 0.0 && wall() > o.wait_s)
        throw std::runtime_error(fmt::format(
            "no capture event within --wait-s {} s (domain {}, run id '{}')", o.wait_s, o.domain,
            o.run_id));
      continue;
    }
    const bool ours = from_plant.accept(*participant, *event_r, ev.header.writer_id, report);
    summary.foreign_samples = from_plant.refused();
    if (!ours) continue;
    heartbeat.step(ev.header.step, ev.header.sim_time_s);
    if (std::optional<msg::DetumblePlan> plan = core.onCapture(ev))
      plan_w->publish(*plan, plan->header.step, plan->header.sim_time_s);
  }
  summary.plans = core.plans();
  summary.republished = core.republished();
  summary.last_status = core.lastStatus();
  // Best effort on shutdown: the plans are transient-local and were delivered long ago.
  if (!participant::waitForAcknowledgments(stop.load(), *plan_w))
    std::fprintf(stderr, "grapple-detumbler: not every reader acknowledged the last plan\n");
  return summary;
}

}  // namespace grapple::detumbler_node

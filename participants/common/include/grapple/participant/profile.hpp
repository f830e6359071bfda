// Where a participant's step loop spends its wall time (the per-step profile of
// docs/performance.md): the loop takes a lap at each boundary between its parts and adds it to
// the part's total; the totals go into the participant's summary JSON, and grapple-launch turns
// the plant's and the controller's into a per-step breakdown (compute, transport, waiting).
// No allocation, no system call beyond steady_clock::now().
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include <fmt/core.h>

namespace grapple::participant {

struct StepProfile {
  using Clock = std::chrono::steady_clock;
  std::uint64_t steps = 0;  // steps the loop completed
  double compute_s = 0.0;   // the participant's own computation
  double publish_s = 0.0;   // filling and writing its samples
  double wait_s = 0.0;      // blocked on the inputs of a step (transport + the other side's work)
  // Of wait_s, the wait for step 0's inputs: once per run, the start of the mission (the peers'
  // start-up, discovery, the first capture plan), not a step's transport. The step period of
  // docs/performance.md leaves it out and reports it beside.
  double first_wait_s = 0.0;
  Clock::time_point first{}, last{};

  // Starts the clock of a part (and of the run at the first call).
  void start() {
    lap_ = Clock::now();
    if (first == Clock::time_point{}) first = lap_;
  }
  // Ends the current part: adds its time to `total` and starts the next one.
  void lap(double& total) {
    const Clock::time_point now = Clock::now();
    total += std::chrono::duration<double>(now - lap_).count();
    lap_ = last = now;
  }
  double span_s() const { return std::chrono::duration<double>(last - first).count(); }
  // {"steps":..,"span_s":..,"compute_s":..,"publish_s":..,"wait_s":..}
  std::string json() const {
    return fmt::format("{{\"steps\":{},\"span_s\":{:.9g},\"compute_s\":{:.9g},\"publish_s\":{:.9g},\"wait_s\":{:.9g},"
                       "\"first_wait_s\":{:.9g}}}",
                       steps, span_s(), compute_s, publish_s, wait_s, first_wait_s);
  }

 private:
  Clock::time_point lap_{};
};

}  // namespace grapple::participant

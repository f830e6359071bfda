// The end of a participant's run: its writers' last samples acknowledged, within one budget.
// Header only (any participant target sees participants/common/include).
#pragma once

#include <algorithm>
#include <chrono>

namespace grapple::participant {

// At the end of a run: waits for every writer's acknowledgments (so the last samples reach the
// logger before the process exits) within ONE budget for all of them, not one per writer, so a
// reader that died costs the budget once. The budget: 2 s after a normal end, 0.5 s when a
// signal stopped the run (the run is being torn down; docs/launch.md). Returns true when all
// acknowledged in time.
template <class... W>
bool waitForAcknowledgments(bool stopped_by_signal, W&... writers) {
  const auto budget = stopped_by_signal ? std::chrono::milliseconds(500) : std::chrono::milliseconds(2000);
  const auto deadline = std::chrono::steady_clock::now() + budget;
  bool all = true;
  const auto one = [&](auto& w) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    all = w.waitForAcknowledgments(std::max(left, std::chrono::milliseconds(0))) && all;
  };
  (one(writers), ...);
  return all;
}

}  // namespace grapple::participant

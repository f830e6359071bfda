// Discovery waits before a run that a stop signal interrupts. Header only (any participant
// target sees participants/common/include).
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>

namespace grapple::participant {

// Waits up to `wait` until `endpoint` (a bus writer or reader) has `count` matches, in slices of
// at most 100 ms so that `*stop` (may be null) is looked at while waiting: the launcher tearing
// a failed start down is honoured at once, not after the whole wait. Returns true when matched;
// false on time-out or once *stop is set (the caller tells the two apart by *stop).
template <class Endpoint>
bool waitForMatchUnlessStopped(Endpoint& endpoint, int count, std::chrono::milliseconds wait,
                               const std::atomic<bool>* stop) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + wait;
  while (Clock::now() < deadline) {
    if (stop != nullptr && stop->load()) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (endpoint.waitForMatch(count, std::clamp(left, std::chrono::milliseconds(1), std::chrono::milliseconds(100))))
      return true;
  }
  return false;
}

}  // namespace grapple::participant

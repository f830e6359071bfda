// A participant's sign of life on grapple/heartbeat (docs/launch.md "Supervision"): beat() is
// called from the participant's own loop, at every step and in every wait (the waits are sliced
// at 100 ms or less), and publishes at most one sample per period. It is not a thread of its
// own on purpose: a loop that hangs (a deadlock, a runaway computation) or a process that is
// stopped, on this host or another, falls silent, and grapple-launch names it after
// --heartbeat-timeout. The destructor sends a last beat with `leaving` set, so a clean exit is
// not taken for a hang.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "grapple/bus/bus.hpp"

namespace grapple::participant {

// A beat every 0.2 s: a reader allowing 6 s (grapple-launch's default) misses 30 before it names one.
inline constexpr double kHeartbeatPeriodS = 0.2;

class Heartbeat {
 public:
  Heartbeat(bus::Participant& participant, std::string name, double period_s = kHeartbeatPeriodS);
  ~Heartbeat();
  Heartbeat(const Heartbeat&) = delete;
  Heartbeat& operator=(const Heartbeat&) = delete;
  // The newest step handled (carried in the beat's header).
  void step(std::uint64_t step, double sim_time_s) {
    step_ = step;
    sim_time_s_ = sim_time_s;
  }
  // Publishes a beat when a period has passed since the last one. [no block: reliable keep-last 1]
  void beat() {
    if (std::chrono::steady_clock::now() >= next_) send(false);
  }
  // Until `count` readers of the beats have matched (tests: a volatile sample written before
  // the writer matched a reader is not delivered to it).
  bool waitForReaders(int count, std::chrono::milliseconds timeout) { return w_->waitForMatch(count, timeout); }

 private:
  void send(bool leaving);

  std::unique_ptr<bus::Writer<msg::Heartbeat>> w_;
  msg::Heartbeat sample_;
  std::chrono::steady_clock::duration period_;
  std::chrono::steady_clock::time_point next_{};
  std::uint64_t step_ = 0;
  double sim_time_s_ = 0.0;
};

}  // namespace grapple::participant

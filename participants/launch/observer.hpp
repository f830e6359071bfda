// What grapple-launch reads to report a mission (mission.md "Mission summary JSON"): phases,
// events and plans off the bus while the mission runs, and after it the plant's states from the
// SQLite log; the mission logic that turns them into the summary's figures is
// grapple_mission_log's MissionObserver (shared with grapple-analyze report). The states are
// read from the log, not off the bus: a launcher reading them live was a fourth reader of every
// state sample, a quarter of the plant's publishing per step (docs/performance.md), and the
// summary is then by construction what the log holds.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "grapple/bus/bus.hpp"
#include "grapple/bus/messages.hpp"
#include "grapple/mission_log/log_file.hpp"
#include "grapple/mission_log/mission_observer.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::launch {

using mission_log::kSettleAfterLatchS;
using mission_log::Observations;

class Observer {
 public:
  Observer(const scenario::Scenario& scenario, const bus::ParticipantOptions& options);
  // Takes every sample that has arrived (non-blocking) and updates phases, events and plans.
  // Returns true when the phase changed or an event or plan arrived (for progress output).
  bool poll();
  // The measurements from the plant's robot and target states in the SQLite log at `path`
  // (written and closed by grapple-logger), judged against the capture time and the plan
  // taken off the bus. Returns false and sets log_error when the log cannot be read.
  // Event keys the bus did not bring are taken from the log first (MissionObserver::
  // completeFromLog; their names in filled_from_log).
  // `plant_steps`: the plant's step count (its summary), for the log's tail in logGaps.
  bool measureFromLog(const std::string& path, std::optional<unsigned long long> plant_steps);
  const std::vector<std::string>& filledFromLog() const { return filled_from_log_; }
  // The steps of the plant's robot states the log read by measureFromLog lacks (a logger that
  // was down, or stopped before the end: the tail); nullopt when no log of this run was read.
  const std::optional<std::vector<mission_log::StepGap>>& logGaps() const { return log_gaps_; }
  const Observations& observations() const { return mission_.observations(); }
  // Before this launcher starts anything: participants of this run already live that clash
  // with the ones it starts (`here`): a participant of one of those names, or another
  // launcher announcing one of them; without announcements (not grapple's own), a writer of
  // mission_status or contact_event (a controller or a plant) when `here` holds those. Waits up
  // to `settle` for discovery. Returns "" when none, else who (name, vendor, host, pid).
  std::string liveRun(std::chrono::milliseconds settle, const std::vector<std::string>& here);
  // The announcements of this run's grapple participants (launchers included) discovery sees
  // now. [no block] [allocates]
  std::vector<bus::Announcement> runAnnouncements();
  // Reads the plant's clock too from now on (runs with faults: they fire at a sim time; the
  // mission status comes once a sim second only). poll() keeps the newest.
  void watchClock() {
    if (!clock_r_) clock_r_ = participant_->createReader(bus::kClock);
  }
  struct SimClock {
    bool seen = false;
    double t_s = 0.0;
    std::uint64_t step = 0;
  };
  const SimClock& clock() const { return clock_; }
  // The newest heartbeat of each participant of this run, by name (poll() takes them), and when
  // it arrived. forget(name): judged again from its next beat (a restarted or continued one).
  struct Beat {
    msg::Heartbeat last;
    std::chrono::steady_clock::time_point at;
  };
  const std::map<std::string, Beat>& beats() const { return beats_; }
  void forget(const std::string& name) { beats_.erase(name); }

 private:
  mission_log::MissionObserver mission_;
  std::vector<std::string> filled_from_log_;
  std::optional<std::vector<mission_log::StepGap>> log_gaps_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Reader<msg::ContactEvent>> contact_r_;
  std::unique_ptr<bus::Reader<msg::CaptureEvent>> capture_r_;
  std::unique_ptr<bus::Reader<msg::CapturePlan>> capture_plan_r_;
  std::unique_ptr<bus::Reader<msg::DetumblePlan>> detumble_plan_r_;
  std::unique_ptr<bus::Reader<msg::MissionStatus>> status_r_;
  std::unique_ptr<bus::Reader<msg::Clock>> clock_r_;
  msg::Clock clock_sample_;  // taken into (no allocation per poll)
  SimClock clock_;
  std::unique_ptr<bus::Reader<msg::Heartbeat>> heartbeat_r_;
  msg::Heartbeat beat_sample_;
  std::map<std::string, Beat> beats_;
};

}  // namespace grapple::launch

// What grapple-launch reads to report a mission (mission.md "Mission summary JSON"): phases,
// events and plans off the bus while the mission runs, and after it the plant's states from the
// SQLite log; the mission logic that turns them into the summary's figures is
// grapple_mission_log's MissionObserver (shared with grapple-analyze report). The states are
// read from the log, not off the bus: a launcher reading them live was a fourth reader of every
// state sample, a quarter of the plant's publishing per step (docs/performance.md), and the
// summary is then by construction what the log holds.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "grapple/bus/bus.hpp"
#include "grapple/bus/messages.hpp"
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
  bool measureFromLog(const std::string& path);
  const std::vector<std::string>& filledFromLog() const { return filled_from_log_; }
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

 private:
  mission_log::MissionObserver mission_;
  std::vector<std::string> filled_from_log_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Reader<msg::ContactEvent>> contact_r_;
  std::unique_ptr<bus::Reader<msg::CaptureEvent>> capture_r_;
  std::unique_ptr<bus::Reader<msg::CapturePlan>> capture_plan_r_;
  std::unique_ptr<bus::Reader<msg::DetumblePlan>> detumble_plan_r_;
  std::unique_ptr<bus::Reader<msg::MissionStatus>> status_r_;
};

}  // namespace grapple::launch

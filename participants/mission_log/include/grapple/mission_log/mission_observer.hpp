// A mission as its samples tell it (mission.md "Mission summary JSON"): phases, events and plans,
// then the plant's robot and target states, converted (grapple/participant/mission_convert.hpp)
// and fed to the mission library's Measures, which measures the summary's figures from them:
// the true target's Euler torque, the base rate, and the end-effector tracking error against the
// detumble plan's rigid-grasp reference. No DDS: grapple-launch feeds it what it takes off the
// bus and the states of the SQLite log; grapple-analyze report feeds it a log.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "grapple/bus/messages.hpp"
#include "grapple/mission/measures.hpp"
#include "grapple/mission_log/log_file.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::mission_log {

// The figures and their code are the mission library's (grapple/mission/measures.hpp): the
// controller measures online with the same code.
using mission::kSettleAfterLatchS;
using mission::Observations;
using mission::TrackingSample;

class MissionObserver {
 public:
  explicit MissionObserver(const scenario::Scenario& scenario) : sc_(scenario), measures_(scenario) {}

  // Each returns true when it changed the phase or brought an event or plan (progress output).
  // Feed events and plans before the states judged against them.
  bool apply(const msg::CapturePlan& cp);
  bool apply(const msg::ContactEvent& ce);
  bool apply(const msg::CaptureEvent& cap);
  bool apply(const msg::DetumblePlan& dp);
  bool apply(const msg::MissionStatus& st);

  // The events, plans and statuses of a log, in logged order. Throws LogFileError.
  void applyEventsFromLog(const LogFile& log);
  // What the bus did not bring (a plan or event this observer missed; seen: a Fast DDS reader
  // of the 200 kB capture plan, 1 run in ~25 under load) taken from the log's events and
  // plans: each event-derived key still empty here gets the log's value. Returns the names of
  // the keys filled (summary key names). Throws LogFileError.
  std::vector<std::string> completeFromLog(const LogFile& log);
  // The measurements from the plant's robot and target states in the log (written and closed
  // by grapple-logger), judged against what apply() took. Returns false and sets log_error when
  // the log cannot be read.
  bool measureStatesFromLog(const std::string& path);
  bool measureStatesFromLog(const LogFile& log);
  // The same measurements from states handed over directly (grapple-analyze mission, which has
  // no log to read): beginStates, each plant state of a step once, in step order (robot, then
  // target), endStates. measureStatesFromLog runs these on the log's states.
  void beginStates();
  void applyState(const msg::RobotState& rs);
  void applyState(const msg::TargetState& ts);
  void endStates() { measures_.markStatesMeasured(true); }
  // No measurements from a log, for this reason (in log_error).
  void failStates(const std::string& why) { measures_.setStatesError(why); }

  // Optional hooks of measureStatesFromLog (the report's figures): every plant state judged,
  // once per step, and the tracking error of each state judged for tracking.
  std::function<void(const msg::RobotState&)> on_robot_state;
  std::function<void(const msg::TargetState&)> on_target_state;
  std::function<void(const TrackingSample&)> on_tracking;

  const Observations& observations() const { return measures_.observations(); }

 private:
  const scenario::Scenario& sc_;
  mission::Measures measures_;
};

}  // namespace grapple::mission_log

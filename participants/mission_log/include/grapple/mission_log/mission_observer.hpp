// A mission as its samples tell it (mission.md "Mission summary JSON"): phases, events and plans,
// then the plant's robot and target states, from which it measures the summary's figures itself
// (independently of the controller): the true target's Euler torque, the base rate, and the
// end-effector tracking error against the detumble plan's rigid-grasp reference
// (grapple_control's endEffectorReference, eq. 25-26). No DDS: grapple-launch feeds it what it
// takes off the bus and the states of the SQLite log; grapple-analyze report feeds it a log.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "grapple/bus/messages.hpp"
#include "grapple/detumble/bezier_path.hpp"
#include "grapple/detumble/workspace.hpp"
#include "grapple/mission_log/log_file.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::mission_log {

// The base rate counts as settled from this long after the latch on (mission.md: the capture
// transient itself is in max_base_rate_rad_s).
inline constexpr double kSettleAfterLatchS = 0.5;

struct Observations {
  msg::Phase phase = msg::Phase::kInit;  // latest phase from the controller
  std::string phase_reason;
  bool terminal = false;  // a terminal phase (STABILIZED, ABORTED, TIMEOUT; CAPTURED in a
                          // scenario without a detumble phase) from the controller
  double terminal_time_s = 0.0;
  bool plant_safe = false;  // the plant reported SAFE
  std::string plant_safe_reason;
  std::uint64_t last_step = 0;  // progress, from the controller's 1 Hz mission status
  bool status_seen = false;     // a status from the controller has arrived
  double sim_time_s = 0.0;
  std::optional<double> capture_time_s;
  std::optional<double> predicted_iem_kg, predicted_fmax_n;
  std::optional<double> measured_fmax_n, contact_duration_s;
  std::optional<double> contact_onset_velocity_m_s, predicted_contact_velocity_m_s;
  std::optional<double> contact_time_s, predicted_contact_time_s;  // first touch; the plan's
  std::optional<double> detumble_T_s, detumble_start_s;
  std::optional<double> stabilized_time_s;
  // The measurements below exist only once measureStatesFromLog read the log (null in the
  // summary otherwise: a run without a logger, or a log that could not be read; see log_error).
  bool states_measured = false;
  std::string log_error;
  std::uint64_t robot_states = 0, target_states = 0;  // read from the log
  // Every control step from one period after the plan's start (the latch) to the end of the
  // run. The latch step itself (the capture impulse) is reported apart.
  std::array<double, 3> max_abs_ee_torque_nm{};
  std::array<double, 3> latch_peak_ee_torque_nm{};  // from the capture to one period after
  double max_base_rate_rad_s = 0.0;              // after capture
  double max_base_rate_settled_rad_s = 0.0;      // from kSettleAfterLatchS after the capture on
  double max_ee_pos_err_m = 0.0, max_ee_att_err = 0.0;  // while detumbling
  // The largest |joint torque| the plant applied before the capture (the approach): no paper
  // bounds it, but a plan the controller cannot follow smoothly shows here first (docs/capture.md,
  // the plan-rate fix of session 5: 370 N m before, 34 N m after, on wang7dof-20).
  double max_approach_joint_torque_nm = 0.0;
  double final_target_rate_rad_s = 0.0;
};

// The end-effector tracking error of one robot state while detumbling (for plots).
struct TrackingSample {
  double t_s = 0.0;
  double pos_err_m = 0.0;
  double att_err = 0.0;
};

class MissionObserver {
 public:
  explicit MissionObserver(const scenario::Scenario& scenario) : sc_(scenario) {}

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

  // Optional hooks of measureStatesFromLog (the report's figures): every plant state judged,
  // once per step, and the tracking error of each state judged for tracking.
  std::function<void(const msg::RobotState&)> on_robot_state;
  std::function<void(const msg::TargetState&)> on_target_state;
  std::function<void(const TrackingSample&)> on_tracking;

  const Observations& observations() const { return obs_; }

 private:
  void onRobotState(const msg::RobotState& s);
  void onTargetState(const msg::TargetState& s);
  const scenario::Scenario& sc_;
  Observations obs_;
  std::optional<detumble::GraspGeometry> grasp_;
  std::optional<detumble::BezierPath> path_;
};

}  // namespace grapple::mission_log

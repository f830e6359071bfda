// The mission's measured figures (mission.md "Mission summary JSON"), in one place for every
// reader of a mission: the controller measures online from the states it steps on, grapple-launch
// and grapple-analyze report from the plant's states in the SQLite log (grapple_mission_log feeds
// them here). Same inputs, same code, same numbers: the controller's summary and the launcher's
// can only differ where their inputs do (the launcher also sees the state after the END command).
//
// Independent of the controller's own view: the true target's Euler torque (the plant's), the
// base rate, and the end-effector tracking error of the plant's end-effector frame against the
// detumble plan's rigid-grasp reference (grapple_control's endEffectorReference, eq. 25-26).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "grapple/detumble/bezier_path.hpp"
#include "grapple/detumble/workspace.hpp"
#include "grapple/mission/inputs.hpp"
#include "grapple/mission/phase.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::mission {

// The base rate counts as settled from this long after the latch on (mission.md: the capture
// transient itself is in max_base_rate_rad_s).
inline constexpr double kSettleAfterLatchS = 0.5;

struct Observations {
  Phase phase = Phase::kInit;  // latest phase from the controller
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
  // The measurements below exist only once states were measured (null in the summary
  // otherwise: a run without a logger, or a log that could not be read; see log_error).
  bool states_measured = false;
  std::string log_error;
  std::uint64_t robot_states = 0, target_states = 0;  // judged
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

// A mission status: the controller's phase (and progress), or the plant's SAFE.
struct StatusReport {
  enum class From : std::uint8_t { kController, kPlant, kOther };
  From from = From::kOther;
  Phase phase = Phase::kInit;
  std::string reason;
  std::uint64_t step = 0;
  double t_s = 0.0;
};

class Measures {
 public:
  explicit Measures(const scenario::Scenario& scenario) : sc_(scenario) {}

  // Each returns true when it changed the phase or brought an event or plan (progress output).
  // Feed a step's events and plans before its states: the states are judged against them.
  bool apply(const CapturePlan& cp);  // the plan flown: the last one before the latch
  bool apply(const ContactEvent& ce);
  bool apply(const CaptureEvent& cap);
  bool apply(const DetumblePlan& dp);  // a rejected plan changes nothing
  bool apply(const StatusReport& st);
  // One state of the plant, once per step, in step order.
  void apply(const RobotSample& s);
  void apply(const TargetSample& s);
  // Forget the state measurements (before judging a log's states again).
  void resetStates();
  // The states judged so far make the measured keys (counted in states_measured).
  void markStatesMeasured(bool ok) { obs_.states_measured = ok; }
  void setStatesError(std::string why) { obs_.log_error = std::move(why); obs_.states_measured = false; }

  // Optional hook: the tracking error of each state judged for tracking (the report's figures).
  std::function<void(const TrackingSample&)> on_tracking;

  // What the tracking error is judged against: the grasp of the capture event and the path of
  // the detumble plan (without them, max_ee_pos_err_m and max_ee_att_err stay 0).
  bool hasGrasp() const { return grasp_.has_value(); }
  bool hasPath() const { return path_.has_value(); }

  const Observations& observations() const { return obs_; }
  Observations& observations() { return obs_; }
  const scenario::Scenario& scenario() const { return sc_; }

 private:
  const scenario::Scenario& sc_;
  Observations obs_;
  std::optional<detumble::GraspGeometry> grasp_;
  std::optional<detumble::BezierPath> path_;
};

}  // namespace grapple::mission

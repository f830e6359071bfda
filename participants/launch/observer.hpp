// What grapple-launch reads off the bus to report a mission (mission.md "Mission summary JSON"):
// phases, events, plans, and the states after capture, from which it computes the summary's
// measurements itself (independently of the controller): the true target's Euler torque, the
// base rate, and the end-effector tracking error against the detumble plan's rigid-grasp
// reference (grapple_control's endEffectorReference, eq. 25-26).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "grapple/bus/bus.hpp"
#include "grapple/bus/messages.hpp"
#include "grapple/detumble/bezier_path.hpp"
#include "grapple/detumble/workspace.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::launch {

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
  std::uint64_t last_step = 0;
  double sim_time_s = 0.0;
  std::optional<double> capture_time_s;
  std::optional<double> predicted_iem_kg, predicted_fmax_n;
  std::optional<double> measured_fmax_n, contact_duration_s;
  std::optional<double> contact_onset_velocity_m_s, predicted_contact_velocity_m_s;
  std::optional<double> contact_time_s, predicted_contact_time_s;  // first touch; the plan's
  std::optional<double> detumble_T_s, detumble_start_s;
  std::optional<double> stabilized_time_s;
  // Every control step from one period after the plan's start (the latch) to the end of the
  // run. The latch step itself (the capture impulse) is reported apart.
  std::array<double, 3> max_abs_ee_torque_nm{};
  std::array<double, 3> latch_peak_ee_torque_nm{};  // from the capture to one period after
  double max_base_rate_rad_s = 0.0;              // after capture
  double max_base_rate_settled_rad_s = 0.0;      // from kSettleAfterLatchS after the capture on
  double max_ee_pos_err_m = 0.0, max_ee_att_err = 0.0;  // while detumbling
  double final_target_rate_rad_s = 0.0;
};

class Observer {
 public:
  Observer(const scenario::Scenario& scenario, const bus::ParticipantOptions& options);
  // Takes every sample that has arrived (non-blocking) and updates phases, events and plans.
  // Returns true when the phase changed or an event or plan arrived (for progress output).
  bool poll();
  // The measurements from the states kept so far (order of arrival across topics does not
  // matter: states are judged against the capture time and the plan once everything is in).
  void computeMeasurements();
  const Observations& observations() const { return obs_; }

 private:
  void onRobotState(const msg::RobotState& s);
  void onTargetState(const msg::TargetState& s);
  const scenario::Scenario& sc_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Reader<msg::RobotState>> robot_r_;
  std::unique_ptr<bus::Reader<msg::TargetState>> target_r_;
  std::unique_ptr<bus::Reader<msg::ContactEvent>> contact_r_;
  std::unique_ptr<bus::Reader<msg::CaptureEvent>> capture_r_;
  std::unique_ptr<bus::Reader<msg::CapturePlan>> capture_plan_r_;
  std::unique_ptr<bus::Reader<msg::DetumblePlan>> detumble_plan_r_;
  std::unique_ptr<bus::Reader<msg::MissionStatus>> status_r_;
  Observations obs_;
  std::vector<msg::RobotState> robot_states_;
  std::vector<msg::TargetState> target_states_;
  std::optional<detumble::GraspGeometry> grasp_;
  std::optional<detumble::BezierPath> path_;
};

}  // namespace grapple::launch

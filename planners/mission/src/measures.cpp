#include "grapple/mission/measures.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "grapple/control/coordination.hpp"
#include "grapple/control/types.hpp"

namespace grapple::mission {

void Measures::apply(const RobotSample& s) {
  ++obs_.robot_states;
  if (!obs_.capture_time_s || s.t_s < *obs_.capture_time_s) {
    for (Eigen::Index j = 0; j < s.tau_applied_Nm.size(); ++j)
      obs_.max_approach_joint_torque_nm = std::max(obs_.max_approach_joint_torque_nm, std::abs(s.tau_applied_Nm[j]));
    return;
  }
  const double w_B = s.state.w_B_I.norm();
  obs_.max_base_rate_rad_s = std::max(obs_.max_base_rate_rad_s, w_B);
  if (s.t_s >= *obs_.capture_time_s + kSettleAfterLatchS - 1e-9)
    obs_.max_base_rate_settled_rad_s = std::max(obs_.max_base_rate_settled_rad_s, w_B);
  if (!path_ || !grasp_ || !obs_.detumble_start_s) return;
  if (s.t_s < *obs_.detumble_start_s) return;
  if (obs_.stabilized_time_s && s.t_s > *obs_.stabilized_time_s) return;
  const control::EndEffectorReference ref = control::endEffectorReference(*path_, *grasp_, s.t_s - *obs_.detumble_start_s);
  const double pos_err = (ref.p_E_I_m - s.p_E_I_m).norm();
  const double att_err = control::quaternionErrorVector(ref.q_IE, s.q_IE).norm();
  obs_.max_ee_pos_err_m = std::max(obs_.max_ee_pos_err_m, pos_err);
  obs_.max_ee_att_err = std::max(obs_.max_ee_att_err, att_err);
  if (on_tracking) on_tracking({s.t_s, pos_err, att_err});
}

void Measures::apply(const TargetSample& s) {
  ++obs_.target_states;
  obs_.final_target_rate_rad_s = s.w_T_I_rad_s.norm();
  if (!obs_.capture_time_s || s.t_s < *obs_.capture_time_s) return;
  const double period = 1.0 / sc_.control.rate_hz;
  const double start = obs_.detumble_start_s.value_or(*obs_.capture_time_s);
  const bool latch = s.t_s < start + period + 1e-9;
  std::array<double, 3>& out = latch ? obs_.latch_peak_ee_torque_nm : obs_.max_abs_ee_torque_nm;
  for (std::size_t i = 0; i < 3; ++i)
    out[i] = std::max(out[i], std::abs(s.euler_torque_T_Nm[static_cast<Eigen::Index>(i)]));
}

void Measures::resetStates() {
  obs_.max_abs_ee_torque_nm = {};
  obs_.latch_peak_ee_torque_nm = {};
  obs_.max_base_rate_rad_s = obs_.max_base_rate_settled_rad_s = obs_.max_ee_pos_err_m = obs_.max_ee_att_err = 0.0;
  obs_.max_approach_joint_torque_nm = 0.0;
  obs_.final_target_rate_rad_s = 0.0;
  obs_.robot_states = obs_.target_states = 0;
  obs_.states_measured = false;
}

bool Measures::apply(const CapturePlan& cp) {
  if (!obs_.capture_time_s) {  // the plan the approach flew (the last one before the latch)
    obs_.predicted_iem_kg = cp.predicted_iem_kg;
    obs_.predicted_fmax_n = cp.predicted_fmax_n;
    obs_.predicted_contact_velocity_m_s = cp.predicted_contact_velocity_m_s;
    obs_.predicted_contact_time_s = cp.capture_time_s;
  }
  return false;
}

bool Measures::apply(const ContactEvent& ce) {
  if (ce.contact_id != 1) return false;  // the first touch is the capture impact
  if (ce.in_contact && !obs_.contact_onset_velocity_m_s) {
    obs_.contact_onset_velocity_m_s = ce.onset_velocity_m_s;
    obs_.contact_time_s = ce.t_s;  // the plant stamps the touch's own time
  }
  obs_.measured_fmax_n = std::max(obs_.measured_fmax_n.value_or(0.0), ce.peak_force_n);
  obs_.contact_duration_s = std::max(obs_.contact_duration_s.value_or(0.0), ce.duration_s);
  return false;
}

bool Measures::apply(const CaptureEvent& cap) {
  if (obs_.capture_time_s) return false;
  obs_.capture_time_s = cap.capture_time_s;
  grasp_ = cap.grasp;
  return true;
}

bool Measures::apply(const DetumblePlan& dp) {
  if (!dp.rejected_reason.empty()) return false;  // no plan (the controller aborts with the reason)
  path_ = dp.path;
  obs_.detumble_T_s = dp.T_s;
  obs_.detumble_start_s = dp.start_time_s;
  return true;
}

bool Measures::apply(const StatusReport& st) {
  bool changed = false;
  if (st.from == StatusReport::From::kController) obs_.status_seen = true;
  if (st.step >= obs_.last_step) {  // progress: the controller's 1 Hz status
    obs_.last_step = st.step;
    obs_.sim_time_s = st.t_s;
  }
  if (st.from == StatusReport::From::kPlant) {
    if (st.phase == Phase::kSafe && !obs_.plant_safe) {
      obs_.plant_safe = true;
      obs_.plant_safe_reason = st.reason;
      changed = true;
    }
    return changed;
  }
  if (st.phase != obs_.phase) changed = true;
  obs_.phase = st.phase;
  obs_.phase_reason = st.reason;
  if (st.phase == Phase::kStabilized && !obs_.stabilized_time_s) obs_.stabilized_time_s = st.t_s;
  if (isTerminal(st.phase, !sc_.has_detumble) && !obs_.terminal) {
    obs_.terminal = true;
    obs_.terminal_time_s = st.t_s;
  }
  return changed;
}

}  // namespace grapple::mission

#include "grapple/mission_log/mission_observer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "grapple/bus/topics.hpp"
#include "grapple/control/coordination.hpp"
#include "grapple/control/types.hpp"
#include "grapple/monitor/json.hpp"
#include "grapple/participant/convert.hpp"

namespace grapple::mission_log {

using participant::quat;
using participant::vec;

void MissionObserver::onRobotState(const msg::RobotState& s) {
  if (!obs_.capture_time_s || s.header.sim_time_s < *obs_.capture_time_s) {
    for (double tau : s.tau_applied_Nm)
      obs_.max_approach_joint_torque_nm = std::max(obs_.max_approach_joint_torque_nm, std::abs(tau));
    return;
  }
  const double w_B = vec(s.base_twist_I.angular_rad_s).norm();
  obs_.max_base_rate_rad_s = std::max(obs_.max_base_rate_rad_s, w_B);
  if (s.header.sim_time_s >= *obs_.capture_time_s + kSettleAfterLatchS - 1e-9)
    obs_.max_base_rate_settled_rad_s = std::max(obs_.max_base_rate_settled_rad_s, w_B);
  if (!path_ || !grasp_ || !obs_.detumble_start_s) return;
  if (s.header.sim_time_s < *obs_.detumble_start_s) return;
  if (obs_.stabilized_time_s && s.header.sim_time_s > *obs_.stabilized_time_s) return;
  const control::EndEffectorReference ref =
      control::endEffectorReference(*path_, *grasp_, s.header.sim_time_s - *obs_.detumble_start_s);
  const Eigen::Vector3d p = vec(s.ee_pose_I.position_m);
  const Eigen::Quaterniond q = quat(s.ee_pose_I.orientation);
  const double pos_err = (ref.p_E_I_m - p).norm();
  const double att_err = control::quaternionErrorVector(ref.q_IE, q).norm();
  obs_.max_ee_pos_err_m = std::max(obs_.max_ee_pos_err_m, pos_err);
  obs_.max_ee_att_err = std::max(obs_.max_ee_att_err, att_err);
  if (on_tracking) on_tracking({s.header.sim_time_s, pos_err, att_err});
}

void MissionObserver::onTargetState(const msg::TargetState& s) {
  if (!obs_.capture_time_s || s.header.sim_time_s < *obs_.capture_time_s) return;
  const double period = 1.0 / sc_.control.rate_hz;
  const double start = obs_.detumble_start_s.value_or(*obs_.capture_time_s);
  const bool latch = s.header.sim_time_s < start + period + 1e-9;
  std::array<double, 3>& out = latch ? obs_.latch_peak_ee_torque_nm : obs_.max_abs_ee_torque_nm;
  for (std::size_t i = 0; i < 3; ++i) out[i] = std::max(out[i], std::abs(s.euler_torque_T_Nm[i]));
}

bool MissionObserver::apply(const msg::CapturePlan& cp) {
  if (!obs_.capture_time_s) {  // the plan the approach flew (the last one before the latch)
    obs_.predicted_iem_kg = cp.predicted_iem_kg;
    obs_.predicted_fmax_n = cp.predicted_fmax_N;
    obs_.predicted_contact_velocity_m_s = cp.predicted_contact_velocity_m_s;
    obs_.predicted_contact_time_s = cp.capture_time_s;
  }
  return false;
}

bool MissionObserver::apply(const msg::ContactEvent& ce) {
  if (ce.contact_id != 1) return false;  // the first touch is the capture impact
  if (ce.in_contact && !obs_.contact_onset_velocity_m_s) {
    obs_.contact_onset_velocity_m_s = ce.onset_velocity_m_s;
    obs_.contact_time_s = ce.header.sim_time_s;  // the plant stamps the touch's own time
  }
  obs_.measured_fmax_n = std::max(obs_.measured_fmax_n.value_or(0.0), ce.peak_force_N);
  obs_.contact_duration_s = std::max(obs_.contact_duration_s.value_or(0.0), ce.duration_s);
  return false;
}

bool MissionObserver::apply(const msg::CaptureEvent& cap) {
  if (obs_.capture_time_s) return false;
  obs_.capture_time_s = cap.capture_time_s;
  grasp_ = participant::graspFromMsg(*sc_.robot.model, sc_.robot.endEffector(), cap.robot, cap.target);
  return true;
}

bool MissionObserver::apply(const msg::DetumblePlan& dp) {
  if (!dp.rejected_reason.empty()) return false;  // no plan (the controller aborts with the reason)
  detumble::BezierPath path;
  try {
    path = participant::pathFromMsg(dp);
  } catch (const std::invalid_argument&) {
    return false;  // not a usable plan (the controller aborts on it and says why)
  }
  path_ = path;
  obs_.detumble_T_s = dp.T_s;
  obs_.detumble_start_s = dp.start_time_s;
  return true;
}

bool MissionObserver::apply(const msg::MissionStatus& st) {
  bool changed = false;
  if (st.header.writer_id.rfind("controller", 0) == 0) obs_.status_seen = true;
  if (st.header.step >= obs_.last_step) {  // progress: the controller's 1 Hz status
    obs_.last_step = st.header.step;
    obs_.sim_time_s = st.header.sim_time_s;
  }
  if (st.header.writer_id.rfind("plant", 0) == 0) {
    if (st.phase == msg::Phase::kSafe && !obs_.plant_safe) {
      obs_.plant_safe = true;
      obs_.plant_safe_reason = st.reason;
      changed = true;
    }
    return changed;
  }
  if (st.phase != obs_.phase) changed = true;
  obs_.phase = st.phase;
  obs_.phase_reason = st.reason;
  if (st.phase == msg::Phase::kStabilized && !obs_.stabilized_time_s) obs_.stabilized_time_s = st.header.sim_time_s;
  if (msg::isTerminal(st.phase, !sc_.has_detumble) && !obs_.terminal) {
    obs_.terminal = true;
    obs_.terminal_time_s = st.header.sim_time_s;
  }
  return changed;
}

namespace {
template <class T>
T parsed(const SampleRow& row) {
  T m;
  const std::string topic(row.topic);
  monitor::fromJson(monitor::Json::parse(row.payload), m, topic);
  return m;
}
}  // namespace

void MissionObserver::applyEventsFromLog(const LogFile& log) {
  // As the launcher takes them off the bus: plans and events before the states, each topic in
  // its writer's order (the log's order is the logger's receive order).
  const std::vector<std::string_view> topics = {bus::kCapturePlan.name, bus::kContactEvent.name,
                                                bus::kCaptureEvent.name, bus::kDetumblePlan.name,
                                                bus::kMissionStatus.name};
  log.forEachSample(topics, [&](const SampleRow& row) {
    if (row.topic == bus::kCapturePlan.name) apply(parsed<msg::CapturePlan>(row));
    else if (row.topic == bus::kContactEvent.name) apply(parsed<msg::ContactEvent>(row));
    else if (row.topic == bus::kCaptureEvent.name) apply(parsed<msg::CaptureEvent>(row));
    else if (row.topic == bus::kDetumblePlan.name) apply(parsed<msg::DetumblePlan>(row));
    else apply(parsed<msg::MissionStatus>(row));
  });
}

std::vector<std::string> MissionObserver::completeFromLog(const LogFile& log) {
  MissionObserver from_log(sc_);
  from_log.applyEventsFromLog(log);
  const Observations& l = from_log.obs_;
  std::vector<std::string> filled;
  const auto fill = [&](std::optional<double>& mine, const std::optional<double>& theirs, const char* key) {
    if (mine || !theirs) return;
    mine = theirs;
    filled.emplace_back(key);
  };
  fill(obs_.capture_time_s, l.capture_time_s, "capture_time_s");
  fill(obs_.predicted_iem_kg, l.predicted_iem_kg, "predicted_iem_kg");
  fill(obs_.predicted_fmax_n, l.predicted_fmax_n, "predicted_fmax_n");
  fill(obs_.measured_fmax_n, l.measured_fmax_n, "measured_fmax_n");
  fill(obs_.contact_duration_s, l.contact_duration_s, "contact_duration_s");
  fill(obs_.contact_onset_velocity_m_s, l.contact_onset_velocity_m_s, "contact_onset_velocity_m_s");
  fill(obs_.predicted_contact_velocity_m_s, l.predicted_contact_velocity_m_s, "predicted_contact_velocity_m_s");
  fill(obs_.contact_time_s, l.contact_time_s, "contact_time_s");
  fill(obs_.predicted_contact_time_s, l.predicted_contact_time_s, "predicted_contact_time_s");
  fill(obs_.detumble_T_s, l.detumble_T_s, "detumble_T_s");
  fill(obs_.detumble_start_s, l.detumble_start_s, "detumble_start_s");
  fill(obs_.stabilized_time_s, l.stabilized_time_s, "stabilized_time_s");
  return filled;
}

bool MissionObserver::measureStatesFromLog(const std::string& path) {
  try {
    const LogFile log(path);
    return measureStatesFromLog(log);
  } catch (const std::exception& e) {
    obs_.log_error = e.what();
    obs_.states_measured = false;
    return false;
  }
}

bool MissionObserver::measureStatesFromLog(const LogFile& log) {
  obs_.max_abs_ee_torque_nm = {};
  obs_.latch_peak_ee_torque_nm = {};
  obs_.max_base_rate_rad_s = obs_.max_base_rate_settled_rad_s = obs_.max_ee_pos_err_m = obs_.max_ee_att_err = 0.0;
  obs_.max_approach_joint_torque_nm = 0.0;
  obs_.robot_states = obs_.target_states = 0;
  obs_.states_measured = false;
  try {
    // Per writer in order; the plant re-sends step 0 until a command arrives: judge it once.
    std::optional<std::uint64_t> robot_step, target_step;
    msg::RobotState rs;
    msg::TargetState ts;
    const std::string robot_topic(bus::kRobotState.name), target_topic(bus::kTargetState.name);
    log.forEachSample({bus::kRobotState.name, bus::kTargetState.name}, [&](const SampleRow& row) {
      if (row.writer_id != "plant") return;
      const monitor::Json j = monitor::Json::parse(row.payload);
      if (row.topic == bus::kRobotState.name) {
        monitor::fromJson(j, rs, robot_topic);
        if (robot_step && rs.header.step <= *robot_step) return;
        robot_step = rs.header.step;
        ++obs_.robot_states;
        onRobotState(rs);
        if (on_robot_state) on_robot_state(rs);
      } else {
        monitor::fromJson(j, ts, target_topic);
        if (target_step && ts.header.step <= *target_step) return;
        target_step = ts.header.step;
        ++obs_.target_states;
        onTargetState(ts);
        if (on_target_state) on_target_state(ts);
        obs_.final_target_rate_rad_s = vec(ts.twist_I.angular_rad_s).norm();
      }
    });
  } catch (const std::exception& e) {
    obs_.log_error = e.what();
    return false;
  }
  obs_.states_measured = true;
  return true;
}

}  // namespace grapple::mission_log

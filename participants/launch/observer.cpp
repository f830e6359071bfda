#include "observer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <sqlite3.h>

#include "grapple/control/coordination.hpp"
#include "grapple/control/types.hpp"
#include "grapple/detumble/from_scenario.hpp"
#include "grapple/monitor/json.hpp"
#include "grapple/participant/convert.hpp"

namespace grapple::launch {

using participant::quat;
using participant::vec;

Observer::Observer(const scenario::Scenario& scenario, const bus::ParticipantOptions& options)
    : sc_(scenario) {
  participant_ = bus::Participant::open(options);
  contact_r_ = participant_->createReader(bus::kContactEvent);
  capture_r_ = participant_->createReader(bus::kCaptureEvent);
  capture_plan_r_ = participant_->createReader(bus::kCapturePlan);
  detumble_plan_r_ = participant_->createReader(bus::kDetumblePlan);
  status_r_ = participant_->createReader(bus::kMissionStatus);
}

void Observer::onRobotState(const msg::RobotState& s) {
  if (!obs_.capture_time_s || s.header.sim_time_s < *obs_.capture_time_s) return;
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
  obs_.max_ee_pos_err_m = std::max(obs_.max_ee_pos_err_m, (ref.p_E_I_m - p).norm());
  obs_.max_ee_att_err =
      std::max(obs_.max_ee_att_err, control::quaternionErrorVector(ref.q_IE, q).norm());
}

void Observer::onTargetState(const msg::TargetState& s) {
  if (!obs_.capture_time_s || s.header.sim_time_s < *obs_.capture_time_s) return;
  const double period = 1.0 / sc_.control.rate_hz;
  const double start = obs_.detumble_start_s.value_or(*obs_.capture_time_s);
  const bool latch = s.header.sim_time_s < start + period + 1e-9;
  std::array<double, 3>& out = latch ? obs_.latch_peak_ee_torque_nm : obs_.max_abs_ee_torque_nm;
  for (std::size_t i = 0; i < 3; ++i) out[i] = std::max(out[i], std::abs(s.euler_torque_T_Nm[i]));
}

bool Observer::poll() {
  bool changed = false;
  const auto now = std::chrono::nanoseconds(0);
  // Events and plans first: the states after them are judged against them.
  msg::CapturePlan cp;
  while (capture_plan_r_->take(cp, now)) {
    if (!obs_.capture_time_s) {  // the plan the approach flew (the last one before the latch)
      obs_.predicted_iem_kg = cp.predicted_iem_kg;
      obs_.predicted_fmax_n = cp.predicted_fmax_N;
      obs_.predicted_contact_velocity_m_s = cp.predicted_contact_velocity_m_s;
      obs_.predicted_contact_time_s = cp.capture_time_s;
    }
  }
  msg::ContactEvent ce;
  while (contact_r_->take(ce, now)) {
    if (ce.contact_id != 1) continue;  // the first touch is the capture impact
    if (ce.in_contact && !obs_.contact_onset_velocity_m_s) {
      obs_.contact_onset_velocity_m_s = ce.onset_velocity_m_s;
      obs_.contact_time_s = ce.header.sim_time_s;  // the plant stamps the touch's own time
    }
    obs_.measured_fmax_n = std::max(obs_.measured_fmax_n.value_or(0.0), ce.peak_force_N);
    obs_.contact_duration_s = std::max(obs_.contact_duration_s.value_or(0.0), ce.duration_s);
  }
  msg::CaptureEvent cap;
  while (capture_r_->take(cap, now)) {
    if (obs_.capture_time_s) continue;
    obs_.capture_time_s = cap.capture_time_s;
    grasp_ = participant::graspFromMsg(*sc_.robot.model, sc_.robot.endEffector(), cap.robot, cap.target);
    changed = true;
  }
  msg::DetumblePlan dp;
  while (detumble_plan_r_->take(dp, now)) {
    if (!dp.rejected_reason.empty()) continue;  // no plan (the controller aborts with the reason)
    detumble::BezierPath path;
    try {
      path = participant::pathFromMsg(dp);
    } catch (const std::invalid_argument&) {
      continue;  // not a usable plan (the controller aborts on it and says why)
    }
    path_ = path;
    obs_.detumble_T_s = dp.T_s;
    obs_.detumble_start_s = dp.start_time_s;
    changed = true;
  }
  msg::MissionStatus st;
  while (status_r_->take(st, now)) {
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
      continue;
    }
    if (st.phase != obs_.phase) changed = true;
    obs_.phase = st.phase;
    obs_.phase_reason = st.reason;
    if (st.phase == msg::Phase::kStabilized && !obs_.stabilized_time_s)
      obs_.stabilized_time_s = st.header.sim_time_s;
    if (msg::isTerminal(st.phase, !sc_.has_detumble) && !obs_.terminal) {
      obs_.terminal = true;
      obs_.terminal_time_s = st.header.sim_time_s;
    }
  }
  return changed;
}

namespace {

// One prepared statement over the log's samples; every failure names the log and what failed.
class LogRows {
 public:
  explicit LogRows(const std::string& path) : path_(path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
      fail("cannot open");
    const std::string sql = fmt::format(
        "SELECT topic, payload FROM samples WHERE writer_id = 'plant' AND topic IN ('{}', '{}') ORDER BY id",
        bus::kRobotState.name, bus::kTargetState.name);
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) fail("not a grapple log");
  }
  ~LogRows() {
    sqlite3_finalize(stmt_);
    sqlite3_close(db_);
  }
  LogRows(const LogRows&) = delete;
  LogRows& operator=(const LogRows&) = delete;
  // Next (topic, payload) row; false at the end.
  bool next(std::string& topic, std::string& payload) {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_DONE) return false;
    if (rc != SQLITE_ROW) fail("reading samples");
    topic = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, 0));
    payload = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, 1));
    return true;
  }

 private:
  [[noreturn]] void fail(const char* what) {
    throw std::runtime_error(fmt::format("log {}: {}: {}", path_, what, db_ ? sqlite3_errmsg(db_) : "out of memory"));
  }
  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace

bool Observer::measureFromLog(const std::string& path) {
  obs_.max_abs_ee_torque_nm = {};
  obs_.latch_peak_ee_torque_nm = {};
  obs_.max_base_rate_rad_s = obs_.max_base_rate_settled_rad_s = obs_.max_ee_pos_err_m = obs_.max_ee_att_err = 0.0;
  obs_.robot_states = obs_.target_states = 0;
  obs_.states_measured = false;
  try {
    LogRows rows(path);
    std::string topic, payload;
    // Per writer in order; the plant re-sends step 0 until a command arrives: judge it once.
    std::optional<std::uint64_t> robot_step, target_step;
    msg::RobotState rs;
    msg::TargetState ts;
    while (rows.next(topic, payload)) {
      const monitor::Json j = monitor::Json::parse(payload);
      if (topic == bus::kRobotState.name) {
        monitor::fromJson(j, rs, topic);
        if (robot_step && rs.header.step <= *robot_step) continue;
        robot_step = rs.header.step;
        ++obs_.robot_states;
        onRobotState(rs);
      } else {
        monitor::fromJson(j, ts, topic);
        if (target_step && ts.header.step <= *target_step) continue;
        target_step = ts.header.step;
        ++obs_.target_states;
        onTargetState(ts);
        obs_.final_target_rate_rad_s = vec(ts.twist_I.angular_rad_s).norm();
      }
    }
  } catch (const std::exception& e) {
    obs_.log_error = e.what();
    return false;
  }
  obs_.states_measured = true;
  return true;
}

}  // namespace grapple::launch

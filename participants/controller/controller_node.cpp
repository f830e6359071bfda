// grapple-controller: the phase machine (Controller) and its loop on the bus. docs/controller.md.
#include "controller_node.hpp"
#include "grapple/participant/discovery.hpp"
#include "grapple/participant/acks.hpp"
#include "grapple/participant/convert.hpp"
#include "grapple/participant/one_writer.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>

#include "grapple/control/from_scenario.hpp"
#include "grapple/detumble/from_scenario.hpp"
#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/workspace.hpp"

namespace grapple::controller_node {
namespace {

using Clock = std::chrono::steady_clock;

// No capture (latch) this long after the capture plan's last sample: ABORTED.
constexpr double kNoCaptureGraceS = 3.0;
using participant::quat;
using participant::vec;

// Length of the coasting reference between the latch and the detumble plan [s] (far longer
// than any plan takes to come; the controller aborts after --wait-s).
constexpr double kCoastPathS = 600.0;

// First non-finite entry of a named array, as "<name>[i] is <value>".
template <class V>
std::string firstBad(const V& v, const char* name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return fmt::format("{}[{}] is {}", name, i, v[i]);
  return "";
}

std::string checkPose(const msg::Pose& p, const char* name) {
  if (auto s = firstBad(p.position_m, "position_m"); !s.empty()) return fmt::format("{}.{}", name, s);
  if (auto s = firstBad(p.orientation, "orientation"); !s.empty()) return fmt::format("{}.{}", name, s);
  const double n = std::sqrt(p.orientation[0] * p.orientation[0] + p.orientation[1] * p.orientation[1] +
                             p.orientation[2] * p.orientation[2] + p.orientation[3] * p.orientation[3]);
  if (std::abs(n - 1.0) > 1e-6) return fmt::format("{}.orientation has norm {} (not unit)", name, n);
  return "";
}
std::string checkTwist(const msg::Twist& t, const char* name) {
  if (auto s = firstBad(t.linear_m_s, "linear_m_s"); !s.empty()) return fmt::format("{}.{}", name, s);
  if (auto s = firstBad(t.angular_rad_s, "angular_rad_s"); !s.empty()) return fmt::format("{}.{}", name, s);
  return "";
}

}  // namespace

std::string checkRobotState(const msg::RobotState& m, int nj) {
  const std::string where = fmt::format("robot_state step {} from '{}'", m.header.step, m.header.writer_id);
  if (m.q_rad.size() != static_cast<std::size_t>(nj) || m.qd_rad_s.size() != static_cast<std::size_t>(nj))
    return fmt::format("{}: {} joint angles and {} rates, the robot has {} joints", where, m.q_rad.size(),
                       m.qd_rad_s.size(), nj);
  for (const std::string& s : {firstBad(m.q_rad, "q_rad"), firstBad(m.qd_rad_s, "qd_rad_s"),
                               checkPose(m.base_pose_I, "base_pose_I"), checkTwist(m.base_twist_I, "base_twist_I"),
                               std::isfinite(m.header.sim_time_s) ? std::string() : std::string("header.sim_time_s is not finite")})
    if (!s.empty()) return where + ": " + s;
  return "";
}

std::string checkTargetState(const msg::TargetState& m) {
  const std::string where = fmt::format("target_state step {} from '{}'", m.header.step, m.header.writer_id);
  for (const std::string& s : {checkPose(m.pose_I, "pose_I"), checkTwist(m.twist_I, "twist_I"),
                               firstBad(m.euler_torque_T_Nm, "euler_torque_T_Nm")})
    if (!s.empty()) return where + ": " + s;
  return "";
}

std::string checkCapturePlan(const msg::CapturePlan& p, int nj) {
  const std::string where = fmt::format("capture plan {} from '{}'", p.plan_id, p.header.writer_id);
  const std::size_t N = p.t_s.size(), n = static_cast<std::size_t>(nj);
  if (p.joint_count != static_cast<std::uint32_t>(nj))
    return fmt::format("{}: joint_count {}, the robot has {} joints", where, p.joint_count, nj);
  if (N < 2) return fmt::format("{}: {} samples (need at least 2)", where, N);
  if (p.q_rad.size() != N * n || p.qd_rad_s.size() != N * n || p.qdd_rad_s2.size() != N * n)
    return fmt::format("{}: q/qd/qdd have {}/{}/{} values, expected {} samples x {} joints", where, p.q_rad.size(),
                       p.qd_rad_s.size(), p.qdd_rad_s2.size(), N, n);
  for (const std::string& s : {firstBad(p.t_s, "t_s"), firstBad(p.q_rad, "q_rad"), firstBad(p.qd_rad_s, "qd_rad_s"),
                               firstBad(p.qdd_rad_s2, "qdd_rad_s2")})
    if (!s.empty()) return where + ": " + s;
  for (std::size_t i = 1; i < N; ++i)
    if (!(p.t_s[i] > p.t_s[i - 1])) return fmt::format("{}: t_s not increasing at sample {}", where, i);
  return "";
}

std::string checkDetumblePlan(const msg::DetumblePlan& p) {
  const std::string where = fmt::format("detumble plan {} from '{}'", p.plan_id, p.header.writer_id);
  if (p.degree < static_cast<std::uint32_t>(detumble::kMinDegree) || p.degree > static_cast<std::uint32_t>(detumble::kMaxDegree))
    return fmt::format("{}: degree {} outside [{}, {}]", where, p.degree, detumble::kMinDegree, detumble::kMaxDegree);
  if (p.control_points_rad.size() != 3u * (p.degree + 1))
    return fmt::format("{}: {} control point values, expected {}", where, p.control_points_rad.size(), 3u * (p.degree + 1));
  if (auto s = firstBad(p.control_points_rad, "control_points_rad"); !s.empty()) return where + ": " + s;
  if (!(std::isfinite(p.T_s) && p.T_s > 0)) return fmt::format("{}: T_s is {}", where, p.T_s);
  if (!std::isfinite(p.start_time_s)) return fmt::format("{}: start_time_s is {}", where, p.start_time_s);
  return "";
}


JointPlan::JointPlan(const msg::CapturePlan& p)
    : id_(p.plan_id), nj_(static_cast<int>(p.joint_count)), t_(p.t_s), q_(p.q_rad), qd_(p.qd_rad_s), qdd_(p.qdd_rad_s2) {}

void JointPlan::sample(double t, control::JointReference& ref) const {
  const std::size_t n = static_cast<std::size_t>(nj_);
  const std::size_t N = t_.size();
  if (t >= t_.back()) {  // held at the last angles, at rest
    for (std::size_t j = 0; j < n; ++j) {
      ref.theta_rad[static_cast<Eigen::Index>(j)] = q_[(N - 1) * n + j];
      ref.theta_dot_rad_s[static_cast<Eigen::Index>(j)] = 0.0;
      ref.theta_ddot_rad_s2[static_cast<Eigen::Index>(j)] = 0.0;
    }
    return;
  }
  const double tc = std::max(t, t_.front());
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), tc) - t_.begin()) - 1;
  const double T = t_[i + 1] - t_[i];
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t a = i * n + j, b = (i + 1) * n + j;
    const capture::Quintic qn = capture::Quintic::make(q_[a], qd_[a], qdd_[a], q_[b], qd_[b], qdd_[b], T);
    double x, v, acc;
    qn.eval(tc - t_[i], x, v, acc);
    ref.theta_rad[static_cast<Eigen::Index>(j)] = x;
    ref.theta_dot_rad_s[static_cast<Eigen::Index>(j)] = v;
    ref.theta_ddot_rad_s2[static_cast<Eigen::Index>(j)] = acc;
  }
}


std::string metricsJson(const Metrics& m, msg::Phase phase, const std::string& reason) {
  std::string r;
  for (char c : reason) {
    if (c == '"' || c == '\\') r += '\\';
    r += (c == '\n' ? ' ' : c);
  }
  return fmt::format(
      "{{\"phase\":\"{}\",\"reason\":\"{}\",\"steps\":{},\"contact_time_s\":{:.17g},\"capture_time_s\":{:.17g},"
      "\"predicted_capture_time_s\":{:.17g},\"contact_v0_m_s\":{:.17g},\"contact_peak_force_N\":{:.17g},"
      "\"predicted_fmax_N\":{:.17g},\"predicted_contact_velocity_m_s\":{:.17g},\"detumble_T_s\":{:.17g},"
      "\"detumble_start_s\":{:.17g},"
      "\"stabilized_time_s\":{:.17g},\"max_approach_joint_err_rad\":{:.17g},\"max_ee_pos_err_m\":{:.17g},"
      "\"max_ee_att_err\":{:.17g},\"max_ee_pos_err_t_s\":{:.17g},\"max_ee_att_err_t_s\":{:.17g},\"max_base_rate_after_capture_rad_s\":{:.17g},"
      "\"max_base_rate_after_capture_1s_rad_s\":{:.17g},\"max_abs_ee_torque_nm\":[{:.17g},{:.17g},{:.17g}],"
      "\"final_target_rate_rad_s\":{:.17g},\"final_base_rate_rad_s\":{:.17g}}}",
      phaseName(phase), r, m.steps, m.contact_time_s, m.capture_time_s, m.predicted_capture_time_s, m.contact_v0_m_s,
      m.contact_peak_force_N, m.predicted_fmax_N, m.predicted_contact_velocity_m_s, m.detumble_T_s, m.detumble_start_s,
      m.stabilized_time_s,
      m.max_approach_joint_err_rad, m.max_ee_pos_err_m, m.max_ee_att_err, m.max_ee_pos_err_t_s, m.max_ee_att_err_t_s, m.max_base_rate_after_capture_rad_s,
      m.max_base_rate_after_capture_1s_rad_s, m.max_abs_ee_torque_T_Nm[0], m.max_abs_ee_torque_T_Nm[1],
      m.max_abs_ee_torque_T_Nm[2], m.final_target_rate_rad_s, m.final_base_rate_rad_s);
}

// ---------------------------------------------------------------------------------------------
Controller::Controller(const scenario::Scenario& sc)
    : sc_(sc),
      robot_(*sc.robot.model),
      ee_(sc.robot.endEffector()),
      nj_(sc.robot.model->nj()),
      end_time_s_(sc.sim.end_time_s),
      track_set_(control::jointTrackingSettingsFromScenario(sc)),
      track_data_(*sc.robot.model),
      coord_set_(control::coordinationSettingsFromScenario(sc)) {
  jref_.theta_rad = Eigen::VectorXd::Zero(nj_);
  jref_.theta_dot_rad_s = Eigen::VectorXd::Zero(nj_);
  jref_.theta_ddot_rad_s2 = Eigen::VectorXd::Zero(nj_);
  if (sc.capture.base_attitude_held) {  // the approach holds the initial attitude (capture.base)
    jref_.q_IB_d = q_hold_ = sc.robot.q_IB;
    hold_set_ = true;
  }
}

bool Controller::terminal() const { return msg::isTerminal(phase_, !sc_.has_detumble); }

void Controller::setPhase(msg::Phase p, std::string reason) {
  if (phase_ == p) return;
  phase_ = p;
  reason_ = std::move(reason);
}

void Controller::abort(const std::string& reason, bool safe_mode) {
  safe_mode_ = safe_mode_ || safe_mode;
  if (phase_ == msg::Phase::kAborted) return;
  phase_ = msg::Phase::kAborted;
  reason_ = reason;
}

bool Controller::setCapturePlan(const msg::CapturePlan& p) {
  if (terminal() || hasCapture()) return false;
  if (const std::string why = checkCapturePlan(p, nj_); !why.empty()) {
    abort(why);
    return false;
  }
  plan_ = std::make_unique<JointPlan>(p);
  metrics_.predicted_fmax_N = p.predicted_fmax_N;
  metrics_.predicted_capture_time_s = p.capture_time_s;
  metrics_.predicted_contact_velocity_m_s = p.predicted_contact_velocity_m_s;
  if (phase_ == msg::Phase::kInit)
    setPhase(msg::Phase::kApproach, fmt::format("capture plan {}: capture at {:.3f} s", p.plan_id, p.capture_time_s));
  return true;
}

void Controller::onContact(const msg::ContactEvent& e) {
  if (metrics_.contact_time_s < 0 && e.in_contact) {
    metrics_.contact_time_s = e.header.sim_time_s;
    metrics_.contact_v0_m_s = e.onset_velocity_m_s;
  }
  if (e.contact_id == 1) metrics_.contact_peak_force_N = std::max(metrics_.contact_peak_force_N, e.peak_force_N);
  if (phase_ == msg::Phase::kApproach && e.in_contact)
    setPhase(msg::Phase::kContact, fmt::format("contact {} at t = {:.6f} s, v0 = {:.4g} m/s", e.contact_id,
                                               e.header.sim_time_s, e.onset_velocity_m_s));
}

bool Controller::onCapture(const msg::CaptureEvent& e) {
  if (captured_ || terminal()) return false;
  std::string why = checkRobotState(e.robot, nj_);
  if (why.empty()) why = checkTargetState(e.target);
  if (!why.empty()) {
    abort("capture event " + std::to_string(e.capture_id) + ": " + why, true);
    return false;
  }
  captured_ = true;
  capture_id_ = e.capture_id;
  metrics_.capture_time_s = e.capture_time_s;
  setPhase(msg::Phase::kCaptured,
           fmt::format("capture {}: latched at t = {:.6f} s{}", e.capture_id, e.capture_time_s,
                       sc_.has_detumble ? "" : " (the scenario has no detumble phase: the mission ends here)"));
  if (sc_.has_detumble) {
    try {
      buildCoordination(e);
      // Until the detumble plan arrives (real time: a step or two), the target coasts: its
      // Euler angles go on at their capture rates (a degree-4 path with evenly spaced points is
      // linear in time), so the arm neither brakes nor drags it (no torque beyond w x I w).
      const Eigen::Vector3d phi0 = detumble::eulerZyxFromQuaternion(quat(e.target.pose_I.orientation));
      const Eigen::Vector3d phi_dot0 = detumble::eulerRatesFromAngularVelocity(phi0, vec(e.target.twist_I.angular_rad_s));
      detumble::BezierPath coast;
      coast.degree = 4;
      coast.duration_s = kCoastPathS;
      coast.control_points.resize(3, 5);
      for (int j = 0; j <= 4; ++j) coast.control_points.col(j) = phi0 + (j / 4.0) * kCoastPathS * phi_dot0;
      coast_ = std::make_unique<control::CoordinationReference>(control::CoordinationReference{coast, q_hold_});
      path_start_s_ = e.capture_time_s;
    } catch (const control::ControlError& err) {
      abort(fmt::format("capture {}: {}", e.capture_id, err.what()));
    }
  } else {
    q_hold_ = participant::robotStateFromMsg(robot_, e.robot).q_IB;
    hold_set_ = true;
  }
  return true;
}

void Controller::buildCoordination(const msg::CaptureEvent& e) {
  // The grasp of the latch instant (the capture event, just after the capture impulse): the
  // end-effector frame in the target frame measured on the robot (so the tip-sphere offset is
  // in it), the target CoM's position and velocity. The plant's latch keeps this relative pose.
  const detumble::GraspGeometry grasp = participant::graspFromMsg(robot_, ee_, e.robot, e.target);
  const model::State s = participant::robotStateFromMsg(robot_, e.robot);
  coord_ = std::make_unique<control::CoordinationModel>(robot_, ee_, control::targetEstimate(sc_), grasp);
  coord_data_ = std::make_unique<control::CoordinationData>(*coord_);
  hold_data_ = std::make_unique<control::JointTrackingData>(coord_->combined());
  q_hold_ = s.q_IB;  // the base attitude held from now on
  hold_set_ = true;
  if (ref_) ref_->q_IB_d = q_hold_;
}

bool Controller::setDetumblePlan(const msg::DetumblePlan& p) {
  if (!hasCapture() || hasDetumblePlan() || terminal() || p.capture_id != capture_id_) return false;
  if (!p.rejected_reason.empty()) {  // the detumbler found no plan it could stand behind
    abort(p.rejected_reason);
    return false;
  }
  if (const std::string why = checkDetumblePlan(p); !why.empty()) {
    abort(why);
    return false;
  }
  ref_ = std::make_unique<control::CoordinationReference>(control::CoordinationReference{participant::pathFromMsg(p), q_hold_});
  path_start_s_ = p.start_time_s;
  metrics_.detumble_T_s = p.T_s;
  setPhase(msg::Phase::kDetumbling,
           fmt::format("detumble plan {} for capture {}: T = {:.4f} s", p.plan_id, p.capture_id, p.T_s));
  return true;
}

void Controller::fill(const Eigen::VectorXd& u, msg::ActuatorCommand& out) const {
  out.mode = msg::CommandMode::kTorque;
  out.base_force_I_N = {u[0], u[1], u[2]};
  out.base_torque_I_Nm = {u[3], u[4], u[5]};
  out.joint_torque_Nm.resize(static_cast<std::size_t>(nj_));
  for (int j = 0; j < nj_; ++j) out.joint_torque_Nm[static_cast<std::size_t>(j)] = u[6 + j];
}

void Controller::commandHold(const model::State& s, msg::ActuatorCommand& out) {
  // Joint rates to zero (no stiffness: hold where it is) and, once the attitude is held (after
  // the latch or an abort), the base rate to zero at that attitude; before that the base is free.
  if (!hold_set_ && terminal()) {
    q_hold_ = s.q_IB;
    hold_set_ = true;
  }
  control::JointTrackingSettings hs = track_set_;
  hs.joints.kp_per_s2 = 0.0;
  hs.base = hold_set_ ? control::BaseMode::kHoldAttitude : control::BaseMode::kFree;
  hs.base_attitude = coord_set_.base_attitude;
  const model::Model& m = coord_ ? coord_->combined() : robot_;
  control::JointTrackingData& d = coord_ ? *hold_data_ : track_data_;
  const control::JointTrackingResult r = control::holdControl(m, hs, d, s, s.theta_rad, q_hold_);
  if (r.status != control::ControlStatus::kOk) {
    if (!terminal()) abort(fmt::format("hold law: {}", control::toString(r.status)));
    out.mode = msg::CommandMode::kZero;
    out.base_force_I_N = out.base_torque_I_Nm = {0, 0, 0};
    out.joint_torque_Nm.assign(static_cast<std::size_t>(nj_), 0.0);
    return;
  }
  fill(d.u, out);
}

bool Controller::step(const msg::RobotState& rs, const msg::TargetState& ts, msg::ActuatorCommand& out) {
  const msg::Phase before = phase_;
  ++metrics_.steps;
  const double t = rs.header.sim_time_s;
  out.header.step = rs.header.step;
  out.header.sim_time_s = t;
  std::string bad = checkRobotState(rs, nj_);
  if (bad.empty()) bad = checkTargetState(ts);
  if (bad.empty() && rs.header.step != ts.header.step)
    bad = fmt::format("robot_state step {} paired with target_state step {}", rs.header.step, ts.header.step);
  if (!bad.empty()) abort(bad, true);
  out.capture_plan_id = plan_ ? plan_->id() : 0;
  out.detumble_plan_id = 0;
  if (safe_mode_) {  // nothing trustworthy to compute from: ask the plant for SAFE
    out.mode = msg::CommandMode::kSafe;
    out.base_force_I_N = out.base_torque_I_Nm = {0, 0, 0};
    out.joint_torque_Nm.assign(static_cast<std::size_t>(nj_), 0.0);
    return phase_ != before;
  }
  const model::State s = participant::robotStateFromMsg(robot_, rs);
  const double w_T = vec(ts.twist_I.angular_rad_s).norm();
  const double w_B = s.w_B_I.norm();
  metrics_.final_target_rate_rad_s = w_T;
  metrics_.final_base_rate_rad_s = w_B;
  if (hasCapture()) {
    metrics_.max_base_rate_after_capture_rad_s = std::max(metrics_.max_base_rate_after_capture_rad_s, w_B);
    if (t >= metrics_.capture_time_s + 1.0)
      metrics_.max_base_rate_after_capture_1s_rad_s = std::max(metrics_.max_base_rate_after_capture_1s_rad_s, w_B);
    for (int i = 0; i < 3; ++i)
      metrics_.max_abs_ee_torque_T_Nm[static_cast<std::size_t>(i)] =
          std::max(metrics_.max_abs_ee_torque_T_Nm[static_cast<std::size_t>(i)],
                   std::abs(ts.euler_torque_T_Nm[static_cast<std::size_t>(i)]));
  }
  if (!terminal() && t >= end_time_s_ - 1e-9)
    setPhase(msg::Phase::kTimeout, fmt::format("sim.end_time_s {} s reached in {}", end_time_s_, phaseName(phase_)));
  try {
    switch (phase_) {
      case msg::Phase::kApproach:
      case msg::Phase::kContact: {
        if (ts.latched) {  // latched but no capture event yet (real time): do not push on
          commandHold(s, out);
          break;
        }
        if (t > plan_->endTime() + kNoCaptureGraceS) {
          abort(fmt::format("no capture by t = {:.3f} s ({} s after the capture plan's end at {:.3f} s)", t,
                            kNoCaptureGraceS, plan_->endTime()));
          commandHold(s, out);
          break;
        }
        plan_->sample(t, jref_);
        const control::JointTrackingResult r = control::jointTrackingControl(robot_, track_set_, track_data_, s, jref_);
        if (r.status != control::ControlStatus::kOk) {
          abort(fmt::format("joint tracking at t = {:.3f} s: {}", t, control::toString(r.status)));
          commandHold(s, out);
          break;
        }
        metrics_.max_approach_joint_err_rad = std::max(metrics_.max_approach_joint_err_rad, r.max_abs_theta_error_rad);
        fill(track_data_.u, out);
        break;
      }
      case msg::Phase::kDetumbling:
      case msg::Phase::kStabilized: {
        const double tp = t - path_start_s_;
        const control::CoordinationResult r =
            control::coordinationControl(*coord_, coord_set_, *ref_, *coord_data_, s, tp);
        if (r.status != control::ControlStatus::kOk) {
          abort(fmt::format("coordination control at t = {:.3f} s: {}", t, control::toString(r.status)));
          commandHold(s, out);
          break;
        }
        out.detumble_plan_id = 1;
        fill(coord_data_->u, out);
        if (phase_ == msg::Phase::kDetumbling) {
          if (metrics_.detumble_start_s < 0) metrics_.detumble_start_s = t;
          if (r.e_p_E_I_m.norm() > metrics_.max_ee_pos_err_m) {
            metrics_.max_ee_pos_err_m = r.e_p_E_I_m.norm();
            metrics_.max_ee_pos_err_t_s = t;
          }
          if (r.d_eps_E_I.norm() > metrics_.max_ee_att_err) {
            metrics_.max_ee_att_err = r.d_eps_E_I.norm();
            metrics_.max_ee_att_err_t_s = t;
          }
          if (w_T < sc_.detumble.stop_rate_rad_s) {
            if (below_since_s_ < 0) below_since_s_ = t;
            if (t - below_since_s_ >= sc_.detumble.hold_time_s - 1e-9) {
              metrics_.stabilized_time_s = t;
              setPhase(msg::Phase::kStabilized,
                       fmt::format("target rate {:.3g} rad/s below {} rad/s for {} s (since t = {:.3f} s)", w_T,
                                   sc_.detumble.stop_rate_rad_s, sc_.detumble.hold_time_s, below_since_s_));
            }
          } else {
            below_since_s_ = -1.0;
          }
        }
        break;
      }
      case msg::Phase::kCaptured:
        if (coast_ && coord_ && !ref_ && !terminal()) {  // real time: the plan is on its way
          const control::CoordinationResult r =
              control::coordinationControl(*coord_, coord_set_, *coast_, *coord_data_, s, t - path_start_s_);
          if (r.status != control::ControlStatus::kOk) {
            abort(fmt::format("coordination control (coasting) at t = {:.3f} s: {}", t, control::toString(r.status)));
            commandHold(s, out);
            break;
          }
          fill(coord_data_->u, out);
          break;
        }
        commandHold(s, out);
        break;
      default:  // INIT (real time, no plan yet), ABORTED, TIMEOUT
        commandHold(s, out);
        break;
    }
  } catch (const control::ControlError& e) {  // bad input the checks above did not catch
    abort(e.what(), true);
    out.mode = msg::CommandMode::kSafe;
    out.base_force_I_N = out.base_torque_I_Nm = {0, 0, 0};
    out.joint_torque_Nm.assign(static_cast<std::size_t>(nj_), 0.0);
  }
  return phase_ != before;
}

// ---------------------------------------------------------------------------------------------
RunSummary run(const NodeOptions& o, const std::atomic<bool>& stop) {
  const scenario::Scenario sc = scenario::loadScenario(o.scenario);
  if (!(std::isfinite(o.wait_s) && o.wait_s > 0))
    throw std::invalid_argument(fmt::format("--wait-s must be > 0, got {}", o.wait_s));
  const bool realtime = o.realtime > 0;
  Controller ctl(sc);
  const int status_every = std::max(1, static_cast<int>(std::lround(sc.control.rate_hz)));  // 1 Hz sim

  auto participant = bus::Participant::open({.vendor = o.vendor, .domain = o.domain, .run_id = o.run_id, .name = "controller", .net = o.net, .starts = {}});
  auto step_r = participant->createReader(bus::kStepState);  // robot + target state of a step, one sample
  auto contact_r = participant->createReader(bus::kContactEvent);
  auto capture_r = participant->createReader(bus::kCaptureEvent);
  auto cplan_r = participant->createReader(bus::kCapturePlan);
  auto dplan_r = participant->createReader(bus::kDetumblePlan);
  auto cmd_w = participant->createWriter(bus::kActuatorCommand);
  auto status_w = participant->createWriter(bus::kMissionStatus);
  const auto wait = std::chrono::milliseconds(static_cast<long long>(o.wait_s * 1000));
  // Discovery waits in 100 ms slices, so that a stop signal (the launcher tearing a failed start
  // down) is honoured at once rather than after --wait-s.
  const auto matched = [&](auto& endpoint, int count) {
    if (participant::waitForMatchUnlessStopped(endpoint, count, wait, &stop)) return true;
    if (stop) throw std::runtime_error("stopped by a signal before the run started");
    return false;
  };
  if (!matched(*step_r, 1))
    throw std::runtime_error(fmt::format("no writer of grapple/step_state (the plant) within --wait-s {} s ({})",
                                         o.wait_s, step_r->describe()));
  if (!matched(*cmd_w, 1))
    throw std::runtime_error(fmt::format("no reader of grapple/actuator_command (the plant) within --wait-s {} s ({})",
                                         o.wait_s, cmd_w->describe()));
  if (o.command_readers > 1 && !matched(*cmd_w, o.command_readers))
    std::fprintf(stderr, "grapple-controller: warning: fewer than %d readers of grapple/actuator_command within %g s (%s)\n",
                 o.command_readers, o.wait_s, cmd_w->describe().c_str());
  if (o.status_readers > 0 && !matched(*status_w, o.status_readers))
    std::fprintf(stderr, "grapple-controller: warning: fewer than %d readers of grapple/mission_status within %g s (%s)\n",
                 o.status_readers, o.wait_s, status_w->describe().c_str());

  RunSummary sum;
  std::map<std::uint64_t, msg::StepState> steps;  // the plant's states, by step
  std::map<std::uint32_t, msg::CaptureEvent> captures;
  std::map<std::uint32_t, msg::DetumblePlan> dplans;
  std::optional<msg::ActuatorCommand> last_cmd;
  std::optional<msg::Phase> published;
  std::uint64_t seq_cmd = 0, seq_status = 0, k = 0;
  double cur_time = 0.0, last_w_T = 0.0, last_w_B = 0.0;
  bool answered_any = false;
  std::optional<double> terminal_since;  // sim time the phase became terminal
  msg::StepState ss;
  msg::ContactEvent ce;
  msg::CaptureEvent cap;
  msg::CapturePlan cp;
  msg::DetumblePlan dp;
  msg::ActuatorCommand cmd;

  auto publishStatus = [&](std::uint64_t step, double t) {
    msg::MissionStatus st;
    st.header.step = step;
    st.header.sim_time_s = t;
    st.header.writer_id = "controller";
    st.header.seq = seq_status++;
    st.phase = ctl.phase();
    st.reason = ctl.reason();
    st.target_rate_rad_s = last_w_T;
    st.base_rate_rad_s = last_w_B;
    status_w->write(st);
    if (!published || *published != ctl.phase()) {
      std::fprintf(ctl.phase() == msg::Phase::kAborted ? stderr : stdout, "grapple-controller: %s at step %llu (t = %.3f s): %s\n",
                   phaseName(ctl.phase()), static_cast<unsigned long long>(step), t, ctl.reason().c_str());
      if (ctl.terminal()) std::printf("grapple-controller: summary %s\n", metricsJson(ctl.metrics(), ctl.phase(), ctl.reason()).c_str());
      std::fflush(stdout);
      std::fflush(stderr);
    }
    published = ctl.phase();
  };
  auto syncStatus = [&](std::uint64_t step, double t) {
    if (!published || *published != ctl.phase()) publishStatus(step, t);
  };
  auto acceptCapturePlan = [&](const msg::CapturePlan& p) {
    // Lockstep: the first plan only (planned from step 0's state while the plant waits there);
    // a re-plan's arrival step depends on wall time, so using it would break determinism.
    // Real time: the newest plan replaces the old one until the latch.
    if (!ctl.hasCapturePlan() || (realtime && !ctl.hasCapture())) {
      if (ctl.setCapturePlan(p))
        std::printf("grapple-controller: using capture plan %llu (planned at step %llu)\n",
                    static_cast<unsigned long long>(p.plan_id), static_cast<unsigned long long>(p.header.step));
      return;
    }
    ++sum.ignored_replans;
    std::printf("grapple-controller: lockstep: capture re-plan %llu (from step %llu) not used\n",
                static_cast<unsigned long long>(p.plan_id), static_cast<unsigned long long>(p.header.step));
  };
  auto storeCapture = [&](const msg::CaptureEvent& e) { captures.emplace(e.capture_id, e); };
  auto storeDetumblePlan = [&](const msg::DetumblePlan& p) { dplans.emplace(p.capture_id, p); };
  auto handleContact = [&](const msg::ContactEvent& e) {
    ctl.onContact(e);
    syncStatus(e.header.step, e.header.sim_time_s);
  };
  // States, by step. Lockstep: a re-sent state of the step already answered gets the same
  // command again (the plant re-sends step 0 until a command arrives).
  auto storeStep = [&](const msg::StepState& m) {
    if (!realtime && m.header.step < k) {
      if (last_cmd && m.header.step == last_cmd->header.step) cmd_w->write(*last_cmd);
      return;
    }
    if (realtime && answered_any && m.header.step < k) return;
    steps[m.header.step] = m;
  };
  const auto no_wait = std::chrono::nanoseconds(0);
  // Every input from its run's one participant of that role; another writer's samples are
  // refused (RunSummary::foreign_samples), each stranger reported once.
  const bool strict = o.strict_writers;
  participant::OneWriter from_plant_states(std::string(bus::kStepState.name), "states", "the controller", "plant", strict),
      from_plant_contacts(std::string(bus::kContactEvent.name), "contact events", "the controller", "plant", strict),
      from_plant_captures(std::string(bus::kCaptureEvent.name), "capture events", "the controller", "plant", strict),
      from_capture_planner(std::string(bus::kCapturePlan.name), "capture plans", "the controller", "capture-planner",
                           strict),
      from_detumbler(std::string(bus::kDetumblePlan.name), "detumble plans", "the controller", "detumbler", strict);
  const auto report = participant::stderrReport("grapple-controller");
  // Takes every sample a reader holds, handing each of its run's writer (`guard`) to `handle`.
  auto drain = [&](auto& reader, participant::OneWriter& guard, auto& sample, const auto& handle) {
    while (reader->take(sample, no_wait)) {
      if (!guard.accept(*participant, *reader, sample.header.writer_id, report)) {
        ++sum.foreign_samples;
        continue;
      }
      handle(sample);
    }
  };
  auto drainInputs = [&] {  // events and plans
    drain(contact_r, from_plant_contacts, ce, handleContact);
    drain(capture_r, from_plant_captures, cap, storeCapture);
    drain(cplan_r, from_capture_planner, cp, acceptCapturePlan);
    drain(dplan_r, from_detumbler, dp, storeDetumblePlan);
  };
  // Every input on one wait-set (the vendor's own wait primitive: a sample on any reader wakes
  // it at once; never a sleep or a timed poll). waitFor blocks until ready() holds, taking and
  // handling whatever arrives on any input meanwhile; the wall deadline is the limit (wait_s),
  // the stop flag is looked at every 100 ms (a deadline for Ctrl-C, not a poll for data).
  auto ws = participant->createWaitSet();
  const int in_step = ws->attach(*step_r), in_contact = ws->attach(*contact_r),
            in_capture = ws->attach(*capture_r), in_cplan = ws->attach(*cplan_r), in_dplan = ws->attach(*dplan_r);
  auto takeReady = [&](const bus::ReadySet& ready) {
    if (ready.contains(in_step)) drain(step_r, from_plant_states, ss, storeStep);
    if (ready.contains(in_contact)) drain(contact_r, from_plant_contacts, ce, handleContact);
    if (ready.contains(in_capture)) drain(capture_r, from_plant_captures, cap, storeCapture);
    if (ready.contains(in_cplan)) drain(cplan_r, from_capture_planner, cp, acceptCapturePlan);
    if (ready.contains(in_dplan)) drain(dplan_r, from_detumbler, dp, storeDetumblePlan);
  };
  auto waitFor = [&](const auto& ready, Clock::duration limit) {
    const auto deadline = Clock::now() + limit;
    while (!ready() && !stop) {
      const auto now = Clock::now();
      if (now >= deadline) break;
      takeReady(ws->waitUntil(std::min<Clock::time_point>(deadline, now + std::chrono::milliseconds(100))));
    }
    return ready();
  };
  // Real time: an event that belongs to a state already here (the capture event of a latched
  // state) is waited for at most one control period.
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / sc.control.rate_hz));

  participant::StepProfile& prof = sum.profile;
  while (!stop) {
    prof.start();
    drain(step_r, from_plant_states, ss, storeStep);
    // The step to answer. Lockstep: step k (waiting on every input at once).
    // Real time: the newest state not older than k.
    std::optional<std::uint64_t> step;
    if (!realtime) {
      if (waitFor([&] { return steps.count(k) > 0; }, wait)) step = k;
    } else if (waitFor([&] { return !steps.empty(); }, wait)) {
      drain(step_r, from_plant_states, ss, storeStep);
      step = steps.rbegin()->first;
    }
    if (stop) break;
    drainInputs();  // events and plans that came with (or before) this step's states
    if (!step) {
      if (!answered_any)
        throw std::runtime_error(fmt::format("no step_state of step {} within --wait-s {} s ({})", k,
                                             o.wait_s, step_r->describe()));
      std::printf("grapple-controller: no state for %.3g s after step %llu: the plant has stopped\n", o.wait_s,
                  static_cast<unsigned long long>(k - 1));
      break;
    }
    const msg::RobotState& r = steps[*step].robot;
    const msg::TargetState& tg = steps[*step].target;
    cur_time = r.header.sim_time_s;
    last_w_T = std::hypot(tg.twist_I.angular_rad_s[0], tg.twist_I.angular_rad_s[1], tg.twist_I.angular_rad_s[2]);
    last_w_B = std::hypot(r.base_twist_I.angular_rad_s[0], r.base_twist_I.angular_rad_s[1], r.base_twist_I.angular_rad_s[2]);
    // Inputs this step needs (lockstep blocks on them; real time uses what has come).
    std::string bad = checkRobotState(r, sc.robot.model->nj());
    if (bad.empty()) bad = checkTargetState(tg);
    if (!bad.empty()) ctl.abort(bad, true);
    if (!ctl.terminal() && !ctl.hasCapturePlan() && !realtime) {
      if (!waitFor([&] { return ctl.hasCapturePlan() || ctl.terminal(); }, wait) &&
          !ctl.terminal() && !stop)
        ctl.abort(fmt::format("no capture plan within --wait-s {} s", o.wait_s));
    }
    if (!ctl.terminal() && tg.latched && !ctl.hasCapture()) {
      // A latch follows a touch: its contact event first, so the phases come in order
      // (touch and latch can fall into one control step; events and states are other writers).
      if (!realtime) waitFor([&] { return ctl.metrics().contact_time_s >= 0.0; }, wait);
      auto have = [&] { return !captures.empty(); };
      if (realtime) waitFor(have, period);
      if (!realtime && !waitFor(have, wait) && !stop)
        ctl.abort(fmt::format("target latched at step {} but no capture event within --wait-s {} s", *step, o.wait_s));
      if (have()) ctl.onCapture(captures.begin()->second);
      syncStatus(*step, cur_time);
    }
    if (!ctl.terminal() && ctl.hasCapture() && !ctl.hasDetumblePlan()) {
      auto have = [&] { return dplans.count(ctl.captureId()) > 0; };
      if (!realtime && !waitFor(have, wait) && !stop)
        ctl.abort(fmt::format("no detumble plan for capture {} within --wait-s {} s", ctl.captureId(), o.wait_s));
      if (have()) ctl.setDetumblePlan(dplans[ctl.captureId()]);
    }
    if (stop) break;
    prof.lap(prof.wait_s);
    syncStatus(*step, cur_time);
    cmd = msg::ActuatorCommand{};
    ctl.step(r, tg, cmd);
    if (ctl.terminal() && !terminal_since) terminal_since = cur_time;
    const bool end_run = terminal_since && o.end_after_terminal_s >= 0.0 &&
                         cur_time >= *terminal_since + o.end_after_terminal_s - 1e-9 &&
                         cmd.mode != msg::CommandMode::kSafe;
    if (end_run) {
      // The mission is over: this step's command is the last one (the plant ends the run).
      if (cmd.mode == msg::CommandMode::kZero) {
        cmd.base_force_I_N = {};
        cmd.base_torque_I_Nm = {};
        std::fill(cmd.joint_torque_Nm.begin(), cmd.joint_torque_Nm.end(), 0.0);
      }
      cmd.mode = msg::CommandMode::kEnd;
    }
    cmd.header.writer_id = "controller";
    cmd.header.seq = seq_cmd++;
    prof.lap(prof.compute_s);
    cmd_w->write(cmd);
    last_cmd = cmd;
    answered_any = true;
    if (!published || *published != ctl.phase() || *step % static_cast<std::uint64_t>(status_every) == 0)
      publishStatus(*step, cur_time);
    prof.lap(prof.publish_s);
    ++prof.steps;
    k = *step + 1;
    steps.erase(steps.begin(), steps.upper_bound(*step));
    if (end_run) {
      std::printf("grapple-controller: ended the run at step %llu (t = %.3f s)\n",
                  static_cast<unsigned long long>(*step), cur_time);
      break;
    }
  }
  if (answered_any) publishStatus(k - 1, cur_time);
  sum.phase = ctl.phase();
  sum.reason = ctl.reason();
  sum.metrics = ctl.metrics();
  participant::waitForAcknowledgments(stop.load(), *cmd_w, *status_w);
  return sum;
}

}  // namespace grapple::controller_node

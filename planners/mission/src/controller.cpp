#include "grapple/mission/controller.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "grapple/control/from_scenario.hpp"
#include "grapple/detumble/euler.hpp"
#include "grapple/detumble/from_scenario.hpp"
#include "grapple/detumble/torque_check.hpp"
#include "grapple/mission/summary_keys.hpp"

namespace grapple::mission {
namespace {

// No capture (latch) this long after the capture plan's last sample: ABORTED.
constexpr double kNoCaptureGraceS = 3.0;
// Length of the coasting reference between the latch and the detumble plan [s] (far longer
// than any plan takes to come; a lockstep loop aborts after its own wait).
constexpr double kCoastPathS = 600.0;

}  // namespace

Controller::Controller(const scenario::Scenario& sc, ControllerOptions options)
    : sc_(sc),
      robot_(*sc.robot.model),
      options_(options),
      ee_(sc.robot.endEffector()),
      nj_(sc.robot.model->nj()),
      end_time_s_(sc.sim.end_time_s),
      track_set_(control::jointTrackingSettingsFromScenario(sc)),
      track_data_(*sc.robot.model),
      coord_set_(control::coordinationSettingsFromScenario(sc)),
      measures_(sc) {
  jref_.theta_rad = Eigen::VectorXd::Zero(nj_);
  jref_.theta_dot_rad_s = Eigen::VectorXd::Zero(nj_);
  jref_.theta_ddot_rad_s2 = Eigen::VectorXd::Zero(nj_);
  cmd_.u = Eigen::VectorXd::Zero(6 + nj_);
  if (sc.capture.base_attitude_held) {  // the approach holds the initial attitude (capture.base)
    jref_.q_IB_d = q_hold_ = sc.robot.q_IB;
    hold_set_ = true;
  }
}

bool Controller::terminal() const { return isTerminal(phase_, !sc_.has_detumble); }

void Controller::setPhase(Phase p, std::string reason, double t_s) {
  if (phase_ == p) return;
  phase_ = p;
  reason_ = std::move(reason);
  measures_.apply(StatusReport{StatusReport::From::kController, phase_, reason_, law_.steps, t_s});
}

void Controller::abort(const std::string& reason, bool safe_mode) {
  safe_mode_ = safe_mode_ || safe_mode;
  if (phase_ == Phase::kAborted) return;
  setPhase(Phase::kAborted, reason, cmd_.t_s);
}

Controller::Offer Controller::offerCapturePlan(const CapturePlan& p) {
  measures_.apply(p);  // as the launcher judges plans: the last one before the latch
  if (plan_ && !options_.realtime) {
    ++law_.ignored_replans;
    return Offer::kIgnored;
  }
  if (terminal() || hasCapture()) return Offer::kRefused;
  std::string why = checkCapturePlan(p, nj_);
  if (why.empty()) why = checkJointLimits(p, robot_.jointLowerLimits_rad(), robot_.jointUpperLimits_rad(), robot_.jointNames());
  if (!why.empty()) {
    abort(fmt::format("capture plan {} (planned at step {}): {}", p.plan_id, p.planned_at_step, why));
    return Offer::kRefused;
  }
  plan_ = std::make_unique<JointPlan>(p);
  if (phase_ == Phase::kInit)
    setPhase(Phase::kApproach, fmt::format("capture plan {}: capture at {:.3f} s", p.plan_id, p.capture_time_s), cmd_.t_s);
  return Offer::kFlown;
}

void Controller::onContact(const ContactEvent& e) {
  measures_.apply(e);
  if (phase_ == Phase::kApproach && e.in_contact)
    setPhase(Phase::kContact,
             fmt::format("contact {} at t = {:.6f} s, v0 = {:.4g} m/s", e.contact_id, e.t_s, e.onset_velocity_m_s), e.t_s);
}

bool Controller::onCapture(const CaptureEvent& e) {
  if (captured_ || terminal()) return false;
  captured_ = true;
  capture_id_ = e.capture_id;
  measures_.apply(e);
  setPhase(Phase::kCaptured,
           fmt::format("capture {}: latched at t = {:.6f} s{}", e.capture_id, e.capture_time_s,
                       sc_.has_detumble ? "" : " (the scenario has no detumble phase: the mission ends here)"),
           e.capture_time_s);
  if (!sc_.has_detumble) {
    q_hold_ = e.robot.q_IB;
    hold_set_ = true;
    return true;
  }
  try {
    buildCoordination(e);
    // Until the detumble plan arrives (real time: a step or two), the target coasts: its Euler
    // angles go on at their capture rates (a degree-4 path with evenly spaced points is linear
    // in time), so the arm neither brakes nor drags it (no torque beyond w x I w).
    const Eigen::Vector3d phi0 = detumble::eulerZyxFromQuaternion(e.target.q_IT);
    const Eigen::Vector3d phi_dot0 = detumble::eulerRatesFromAngularVelocity(phi0, e.target.w_T_I_rad_s);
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
  return true;
}

void Controller::buildCoordination(const CaptureEvent& e) {
  // The grasp of the latch instant (the capture event, just after the capture impulse): the
  // end-effector frame in the target frame measured on the robot (so the tip-sphere offset is
  // in it), the target CoM's position and velocity. The plant's latch keeps this relative pose.
  coord_ = std::make_unique<control::CoordinationModel>(robot_, ee_, control::targetEstimate(sc_), e.grasp);
  coord_data_ = std::make_unique<control::CoordinationData>(*coord_);
  hold_data_ = std::make_unique<control::JointTrackingData>(coord_->combined());
  q_hold_ = e.robot.q_IB;  // the base attitude held from now on
  hold_set_ = true;
  if (ref_) ref_->q_IB_d = q_hold_;
}

bool Controller::setDetumblePlan(const DetumblePlan& p) {
  if (!hasCapture() || hasDetumblePlan() || terminal() || p.capture_id != capture_id_) return false;
  if (!p.rejected_reason.empty()) {  // the detumbler found no plan it could stand behind
    abort(p.rejected_reason);
    return false;
  }
  // The path flown must keep the estimated target's Euler torque within the scenario's limits
  // (eq. 21): certified here again as the detumbler certified it (torque_check.hpp), so a plan
  // from anyone else, or a wrong one, is refused with the bound it breaks.
  const detumble::PsoOptions po = detumble::optionsFromScenario(sc_);
  const detumble::TorqueCheck tc = detumble::checkTorque(p.path, sc_.estimate.mass.I_kgm2, sc_.detumble.torque_limit_nm,
                                                         po.certify_intervals, po.certify_max_depth);
  if (!tc.certified) {
    abort(fmt::format("detumble plan {} for capture {}: the estimated target's torque is not within the limits: bound "
                      "({:.4g}, {:.4g}, {:.4g}) N m, sampled peak ({:.4g}, {:.4g}, {:.4g}) N m, limit ({:.4g}, {:.4g}, {:.4g}) N m",
                      p.plan_id, p.capture_id, tc.upper_bound_Nm.x(), tc.upper_bound_Nm.y(), tc.upper_bound_Nm.z(),
                      tc.max_sampled_Nm.x(), tc.max_sampled_Nm.y(), tc.max_sampled_Nm.z(), sc_.detumble.torque_limit_nm.x(),
                      sc_.detumble.torque_limit_nm.y(), sc_.detumble.torque_limit_nm.z()));
    return false;
  }
  measures_.apply(p);
  ref_ = std::make_unique<control::CoordinationReference>(control::CoordinationReference{p.path, q_hold_});
  path_start_s_ = p.start_time_s;
  setPhase(Phase::kDetumbling, fmt::format("detumble plan {} for capture {}: T = {:.4f} s", p.plan_id, p.capture_id, p.T_s),
           p.start_time_s);
  return true;
}

void Controller::commandZero(CommandMode mode) {
  cmd_.mode = mode;
  cmd_.u.setZero();
}

void Controller::commandHold(const model::State& s) {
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
    commandZero(CommandMode::kZero);
    return;
  }
  cmd_.mode = CommandMode::kTorque;
  cmd_.u = d.u;
}

const Command& Controller::stepUnusable(std::uint64_t step, double t_s, const std::string& why) {
  ++law_.steps;
  cmd_.step = step;
  cmd_.t_s = t_s;
  abort(why, true);
  cmd_.capture_plan_id = plan_ ? plan_->id() : 0;
  cmd_.detumble_plan_id = 0;
  commandZero(CommandMode::kSafe);
  finish(t_s);
  return cmd_;
}

const Command& Controller::step(const RobotSample& rs, const TargetSample& ts) {
  if (rs.step != ts.step)
    return stepUnusable(rs.step, rs.t_s,
                        fmt::format("robot_state step {} paired with target_state step {}", rs.step, ts.step));
  if (safe_mode_) return stepUnusable(rs.step, rs.t_s, reason_);
  ++law_.steps;
  const double t = rs.t_s;
  cmd_.step = rs.step;
  cmd_.t_s = t;
  cmd_.capture_plan_id = plan_ ? plan_->id() : 0;
  cmd_.detumble_plan_id = 0;
  measures_.apply(rs);
  measures_.apply(ts);
  if (!terminal() && t >= end_time_s_ - 1e-9)
    setPhase(Phase::kTimeout, fmt::format("sim.end_time_s {} s reached in {}", end_time_s_, phaseName(phase_)), t);
  try {
    stepLaws(rs.state, ts, t);
  } catch (const control::ControlError& e) {  // bad input the edge's checks did not catch
    abort(e.what(), true);
    commandZero(CommandMode::kSafe);
  }
  finish(t);
  return cmd_;
}

void Controller::finish(double t) {
  if (terminal() && !terminal_since_s_) terminal_since_s_ = t;
  if (!terminal_since_s_ || options_.end_after_terminal_s < 0.0 || cmd_.mode == CommandMode::kSafe) return;
  if (t < *terminal_since_s_ + options_.end_after_terminal_s - 1e-9) return;
  // The mission is over: this step's command is the last one (the plant ends the run).
  if (cmd_.mode == CommandMode::kZero) cmd_.u.setZero();
  cmd_.mode = CommandMode::kEnd;
  ended_ = true;
}

void Controller::stepLaws(const model::State& s, const TargetSample& ts, double t) {
  const double w_T = ts.w_T_I_rad_s.norm();
  switch (phase_) {
    case Phase::kApproach:
    case Phase::kContact: {
      if (ts.latched) {  // latched but no capture event yet (real time): do not push on
        commandHold(s);
        return;
      }
      if (t > plan_->endTime() + kNoCaptureGraceS) {
        abort(fmt::format("no capture by t = {:.3f} s ({} s after the capture plan's end at {:.3f} s)", t,
                          kNoCaptureGraceS, plan_->endTime()));
        commandHold(s);
        return;
      }
      plan_->sample(t, jref_);
      const control::JointTrackingResult r = control::jointTrackingControl(robot_, track_set_, track_data_, s, jref_);
      if (r.status != control::ControlStatus::kOk) {
        abort(fmt::format("joint tracking at t = {:.3f} s: {}", t, control::toString(r.status)));
        commandHold(s);
        return;
      }
      law_.max_approach_joint_err_rad = std::max(law_.max_approach_joint_err_rad, r.max_abs_theta_error_rad);
      cmd_.mode = CommandMode::kTorque;
      cmd_.u = track_data_.u;
      return;
    }
    case Phase::kDetumbling:
    case Phase::kStabilized: {
      const control::CoordinationResult r = control::coordinationControl(*coord_, coord_set_, *ref_, *coord_data_, s, t - path_start_s_);
      if (r.status != control::ControlStatus::kOk) {
        abort(fmt::format("coordination control at t = {:.3f} s: {}", t, control::toString(r.status)));
        commandHold(s);
        return;
      }
      cmd_.detumble_plan_id = 1;
      cmd_.mode = CommandMode::kTorque;
      cmd_.u = coord_data_->u;
      if (phase_ != Phase::kDetumbling) return;
      if (law_.detumble_start_s < 0) law_.detumble_start_s = t;
      if (r.e_p_E_I_m.norm() > law_.max_ee_pos_err_m) {
        law_.max_ee_pos_err_m = r.e_p_E_I_m.norm();
        law_.max_ee_pos_err_t_s = t;
      }
      if (r.d_eps_E_I.norm() > law_.max_ee_att_err) {
        law_.max_ee_att_err = r.d_eps_E_I.norm();
        law_.max_ee_att_err_t_s = t;
      }
      if (w_T >= sc_.detumble.stop_rate_rad_s) {
        below_since_s_ = -1.0;
        return;
      }
      if (below_since_s_ < 0) below_since_s_ = t;
      if (t - below_since_s_ >= sc_.detumble.hold_time_s - 1e-9)
        setPhase(Phase::kStabilized,
                 fmt::format("target rate {:.3g} rad/s below {} rad/s for {} s (since t = {:.3f} s)", w_T,
                             sc_.detumble.stop_rate_rad_s, sc_.detumble.hold_time_s, below_since_s_),
                 t);
      return;
    }
    case Phase::kCaptured:
      if (coast_ && coord_ && !ref_ && !terminal()) {  // real time: the plan is on its way
        const control::CoordinationResult r =
            control::coordinationControl(*coord_, coord_set_, *coast_, *coord_data_, s, t - path_start_s_);
        if (r.status != control::ControlStatus::kOk) {
          abort(fmt::format("coordination control (coasting) at t = {:.3f} s: {}", t, control::toString(r.status)));
          commandHold(s);
          return;
        }
        cmd_.mode = CommandMode::kTorque;
        cmd_.u = coord_data_->u;
        return;
      }
      commandHold(s);
      return;
    default:  // INIT (real time, no plan yet), ABORTED, TIMEOUT
      commandHold(s);
      return;
  }
}

nlohmann::ordered_json Controller::summary() const {
  nlohmann::ordered_json j;
  j["phase"] = phaseName(phase_);
  j["reason"] = reason_;
  j["steps"] = law_.steps;
  Observations ob = measures_.observations();
  ob.states_measured = ob.robot_states > 0;
  addMeasuredKeys(ob, sc_, j);
  nlohmann::ordered_json law;
  law["max_approach_joint_err_rad"] = law_.max_approach_joint_err_rad;
  law["max_ee_pos_err_m"] = law_.max_ee_pos_err_m;
  law["max_ee_att_err"] = law_.max_ee_att_err;
  law["max_ee_pos_err_t_s"] = law_.max_ee_pos_err_t_s;
  law["max_ee_att_err_t_s"] = law_.max_ee_att_err_t_s;
  law["detumble_start_s"] = law_.detumble_start_s;
  law["ignored_replans"] = law_.ignored_replans;
  j["law"] = law;
  return j;
}

}  // namespace grapple::mission

// The plant's step protocol without a bus: plant_core.hpp.
#include "plant_core.hpp"

#include <fmt/core.h>

#include <cmath>
#include <stdexcept>

#include "grapple/participant/convert.hpp"

namespace grapple::plant_node {
namespace {
using participant::poseMsg;
using participant::vec3Msg;
}  // namespace

namespace {

// A robot measurement as a robot_state message (header left to the caller).
void robotMsg(const plant::RobotMeasurement& r, int nj, msg::RobotState& out) {
  Eigen::Isometry3d X_IB = Eigen::Isometry3d::Identity();
  X_IB.linear() = r.state.q_IB.normalized().toRotationMatrix();
  X_IB.translation() = r.state.p_B_I;
  out.base_pose_I = poseMsg(X_IB);
  out.base_twist_I.linear_m_s = vec3Msg(r.state.v_B_I);
  out.base_twist_I.angular_rad_s = vec3Msg(r.state.w_B_I);
  out.q_rad.resize(static_cast<std::size_t>(nj));
  out.qd_rad_s.resize(static_cast<std::size_t>(nj));
  out.tau_applied_Nm.resize(static_cast<std::size_t>(nj));
  out.at_limit.resize(static_cast<std::size_t>(nj));
  for (int j = 0; j < nj; ++j) {
    const std::size_t k = static_cast<std::size_t>(j);
    out.q_rad[k] = r.state.theta_rad[j];
    out.qd_rad_s[k] = r.state.theta_dot_rad_s[j];
    out.tau_applied_Nm[k] = r.tau_applied_Nm[j];
    out.at_limit[k] = r.at_limit[k];
  }
  out.ee_pose_I = poseMsg(r.X_IE);
  out.ee_twist_I.linear_m_s = vec3Msg(r.V_E.head<3>());
  out.ee_twist_I.angular_rad_s = vec3Msg(r.V_E.tail<3>());
  out.system_com_I_m = vec3Msg(r.com_I);
  out.linear_momentum_I_Ns = vec3Msg(r.P_I);
  out.angular_momentum_I_Nms = vec3Msg(r.L_I);
}

// A target measurement as a target_state message (header left to the caller).
void targetMsg(const plant::TargetMeasurement& t, bool latched, msg::TargetState& out) {
  out.pose_I = poseMsg(t.X_IT);
  out.twist_I.linear_m_s = vec3Msg(t.v_T_I);
  out.twist_I.angular_rad_s = vec3Msg(t.w_T_I);
  out.grasp_pose_I = poseMsg(t.X_IG);
  out.grasp_twist_I.linear_m_s = vec3Msg(t.v_G_I);
  out.grasp_twist_I.angular_rad_s = vec3Msg(t.w_T_I);
  out.euler_torque_T_Nm = vec3Msg(t.euler_torque_T_Nm);
  out.latched = latched;
}

}  // namespace

void fillRobotState(plant::Plant& p, msg::RobotState& out) { robotMsg(p.robot(), p.model().nj(), out); }

void fillTargetState(plant::Plant& p, msg::TargetState& out) { targetMsg(p.target(), p.latched(), out); }

void fillContactEvent(const plant::ContactEpisode& e, const plant::ContactSample& c, bool in_contact,
                      msg::ContactEvent& out) {
  out.contact_id = e.id;
  out.in_contact = in_contact;
  out.penetration_m = in_contact ? c.penetration_m : 0.0;
  out.penetration_rate_m_s = c.rate_m_s;
  out.normal_I = vec3Msg(c.normal_I);
  out.point_I_m = vec3Msg(c.point_I);
  out.force_N = in_contact ? c.force_n : 0.0;
  out.peak_force_N = e.peak_force_n;
  out.impulse_N_s = e.impulse_n_s;
  out.onset_velocity_m_s = e.onset_velocity_m_s;
  out.duration_s = e.duration_s;
}

void fillContactTrace(const plant::ContactEpisode& e, const plant::ContactTrace* t, msg::ContactTrace& out) {
  out.contact_id = e.id;
  out.start_time_s = e.start_time_s;
  out.end_time_s = e.end_time_s;
  out.onset_velocity_m_s = e.onset_velocity_m_s;
  out.lambda = e.lambda;
  out.ended_by_latch = e.ended_by_latch;
  if (t == nullptr || t->episode_id != e.id) {
    out.truncated = true;
    out.t_s.clear();
    out.penetration_m.clear();
    out.penetration_rate_m_s.clear();
    out.force_N.clear();
    return;
  }
  out.truncated = t->truncated();
  out.t_s = t->t_s;
  out.penetration_m = t->penetration_m;
  out.penetration_rate_m_s = t->rate_m_s;
  out.force_N = t->force_n;
}

void fillCaptureEvent(const plant::CaptureRecord& c, const plant::Plant& p, msg::CaptureEvent& out) {
  out.capture_id = 1;
  out.capture_time_s = c.time_s;
  robotMsg(c.robot, p.model().nj(), out.robot);
  out.robot.header.sim_time_s = c.time_s;
  targetMsg(c.target, true, out.target);
  out.target.header.sim_time_s = c.time_s;
  out.grasp_in_ee = poseMsg(c.X_EG);
}

std::string toActuation(const msg::ActuatorCommand& cmd, int nj, plant::Actuation& out) {
  const auto mode = static_cast<unsigned>(cmd.mode);
  if (mode > static_cast<unsigned>(msg::CommandMode::kEnd)) {
    return fmt::format("unknown mode {} (valid: 0 torque, 1 zero, 2 safe, 3 end)", mode);
  }
  if (static_cast<int>(cmd.joint_torque_Nm.size()) != nj) {
    return fmt::format("joint_torque_Nm has {} values, the robot has {} joints", cmd.joint_torque_Nm.size(), nj);
  }
  plant::Actuation a;
  a.base_force_I_N = Eigen::Vector3d(cmd.base_force_I_N[0], cmd.base_force_I_N[1], cmd.base_force_I_N[2]);
  a.base_torque_I_Nm = Eigen::Vector3d(cmd.base_torque_I_Nm[0], cmd.base_torque_I_Nm[1], cmd.base_torque_I_Nm[2]);
  a.joint_torque_Nm = Eigen::Map<const Eigen::VectorXd>(cmd.joint_torque_Nm.data(), nj);
  // Checked whatever the mode: a NaN is a fault of the sender even in a zero command.
  const std::string why = plant::checkActuation(a, nj);
  if (!why.empty()) return why;
  if (cmd.mode != msg::CommandMode::kTorque && cmd.mode != msg::CommandMode::kEnd) {
    a.base_force_I_N.setZero();
    a.base_torque_I_Nm.setZero();
    a.joint_torque_Nm.setZero();
  }
  out = a;
  return "";
}

Core::Core(const scenario::Scenario& sc, double end_time_s, double realtime, Stampers stampers, Outputs& out,
           std::shared_ptr<spdlog::logger> log)
    : log_(std::move(log)),
      plant_(sc),
      nj_(plant_.model().nj()),
      period_(1.0 / sc.control.rate_hz),
      end_time_(end_time_s),
      st_(stampers),
      out_(out) {
  if (!(std::isfinite(end_time_) && end_time_ >= 0))
    throw std::invalid_argument(fmt::format("--end-time must be >= 0, got {}", end_time_));
  msg::Clock& clk = step_sample_.step_clock;
  clk.dt_s = period_;
  clk.mode = realtime > 0 ? msg::ClockMode::kRealtime : msg::ClockMode::kLockstep;
  clk.realtime_factor = realtime > 0 ? realtime : 0.0;
  act_.joint_torque_Nm = Eigen::VectorXd::Zero(nj_);
}

const msg::StepState& Core::state(std::uint64_t k, double wall_time_s) {
  const double t = plant_.time_s();
  msg::Clock& clk = step_sample_.step_clock;
  msg::RobotState& rs = step_sample_.robot;
  msg::TargetState& ts = step_sample_.target;
  st_.clock->stamp(clk.header, k, t);
  clk.wall_time_s = wall_time_s;
  fillRobotState(plant_, rs);
  st_.robot->stamp(rs.header, k, t);  // whether or not robot_state is written (the step sample holds it)
  fillTargetState(plant_, ts);
  st_.target->stamp(ts.header, k, t);
  st_.step->stamp(step_sample_.header, k, t);
  digest_.add(rs);
  digest_.add(ts);
  return step_sample_;
}

std::string Core::endsHere() const {
  if (end_requested_) return "controller";
  if (plant_.time_s() >= end_time_ - 1e-9) return "end_time";
  return "";
}

void Core::enterSafe(std::uint64_t step, const std::string& reason) {
  if (safe_) return;
  safe_ = true;
  act_.base_force_I_N.setZero();
  act_.base_torque_I_Nm.setZero();
  act_.joint_torque_Nm.setZero();
  plant_.zeroActuation();
  msg::MissionStatus st;
  st_.status->stamp(st.header, step, plant_.time_s());
  st.phase = msg::Phase::kSafe;
  st.reason = reason;
  st.target_rate_rad_s = plant_.target().w_T_I.norm();
  st.base_rate_rad_s = plant_.robot().state.w_B_I.norm();
  out_.status(st);
  log_->error("SAFE: {}", reason);
}

bool Core::apply(const msg::ActuatorCommand& c, std::uint64_t k) {
  plant::Actuation a;
  const std::string why = toActuation(c, nj_, a);
  if (!why.empty()) {
    ++rejected_;
    log_->error("rejected actuator command for step {} from '{}': {}; not applied (previous command held)", c.header.step,
                c.header.writer_id, why);
    return false;
  }
  if (c.mode == msg::CommandMode::kSafe) {
    enterSafe(k, fmt::format("controller '{}' requested SAFE at step {}", c.header.writer_id, c.header.step));
    return true;
  }
  if (c.mode == msg::CommandMode::kEnd && !end_requested_) {
    end_requested_ = true;
    log_->info("controller '{}' ended the run at step {}", c.header.writer_id, c.header.step);
  }
  if (!safe_) {
    act_ = a;
    plant_.setActuation(act_);
  }
  return true;
}

void Core::advance(std::uint64_t k) {
  if (!plant_.step(period_)) {
    enterSafe(k, plant_.fault());
    throw std::runtime_error(plant_.fault());
  }
  publishEvents(k + 1);
  reportJointLimits();
}

void Core::publishEvents(std::uint64_t k) {
  const auto& eps = plant_.episodes();
  const plant::ContactSample c = plant_.contact();
  for (std::size_t i = episodes_closed_; i < eps.size(); ++i) {
    const plant::ContactEpisode& e = eps[i];
    msg::ContactEvent ev;
    if (i >= episodes_seen_) {  // touch
      fillContactEvent(e, c, true, ev);
      ev.force_N = e.peak_force_n > 0 && !e.active ? 0.0 : c.force_n;
      st_.contact->stamp(ev.header, k, e.start_time_s);
      out_.contact(ev);
      episodes_seen_ = i + 1;
      log_->info("contact {}: touch at t = {:.6f} s, v0 = {:.6g} m/s", e.id, e.start_time_s, e.onset_velocity_m_s);
      if (e.active) continue;
    }
    fillContactEvent(e, c, e.active, ev);
    st_.contact->stamp(ev.header, k, plant_.time_s());
    out_.contact(ev);  // periodic while in contact; final on separation / latch
    if (e.active) continue;
    episodes_closed_ = i + 1;
    // The episode's sub-step history, once, stamped with its end (docs/plant.md).
    const plant::ContactTrace* t = plant_.trace(e.id);
    fillContactTrace(e, t, trace_);
    st_.trace->stamp(trace_.header, k, e.end_time_s);
    out_.trace(trace_);
    if (trace_.truncated) {
      log_->warn("contact {}: trace truncated ({} of {} sub-steps kept)", e.id, trace_.force_N.size(),
                 t != nullptr ? t->substeps : 0);
    }
    log_->info("contact {}: {} at t = {:.6f} s, peak {:.6g} N, impulse {:.6g} N s, duration {:.6g} s", e.id,
               e.ended_by_latch ? "latched" : "separated", e.end_time_s, e.peak_force_n, e.impulse_n_s, e.duration_s);
  }
  publishCapture(k);
}

void Core::publishCapture(std::uint64_t k) {
  if (capture_sent_ || !plant_.capture()) return;
  msg::CaptureEvent ce;
  fillCaptureEvent(*plant_.capture(), plant_, ce);
  st_.capture->stamp(ce.header, k, plant_.capture()->time_s);
  ce.robot.header = ce.header;
  ce.target.header = ce.header;
  out_.capture(ce);
  capture_sent_ = true;
  log_->info("capture at t = {:.6f} s", plant_.capture()->time_s);
}

void Core::reportJointLimits() {  // reported when hit (the flags are in robot_state)
  if (plant_.jointLimitHits() == limit_hits_) return;
  limit_hits_ = plant_.jointLimitHits();
  const plant::RobotMeasurement& r = plant_.robot();
  std::string joints;
  for (int j = 0; j < nj_; ++j) {
    if (r.at_limit[static_cast<std::size_t>(j)]) joints += (joints.empty() ? "" : ", ") + plant_.model().jointNames()[static_cast<std::size_t>(j)];
  }
  log_->warn("joint limit reached at t = {:.3f} s: {}", plant_.time_s(), joints);
}

}  // namespace grapple::plant_node

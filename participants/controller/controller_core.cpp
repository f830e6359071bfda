// The controller's side of the step protocol without a bus: controller_core.hpp.
#include "controller_core.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "grapple/detumble/detumble.hpp"
#include "grapple/participant/mission_convert.hpp"

namespace grapple::controller_node {
namespace {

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
  const std::string why = mission::checkCapturePlan(participant::capturePlanFromMsg(p), nj);
  return why.empty() ? why : fmt::format("capture plan {} from '{}': {}", p.plan_id, p.header.writer_id, why);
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


Core::Core(const scenario::Scenario& sc, mission::ControllerOptions options, StatusSink status, std::FILE* out)
    : sc_(sc),
      ctl_(sc, options),
      robot_(*sc.robot.model),
      nj_(robot_.nj()),
      status_every_(static_cast<std::uint64_t>(std::max(1, static_cast<int>(std::lround(sc.control.rate_hz))))),
      status_(std::move(status)),
      out_(out) {}

void Core::publishStatus(std::uint64_t step, double t) {
  msg::MissionStatus st;
  st.header.step = step;
  st.header.sim_time_s = t;
  st.phase = ctl_.phase();
  st.reason = ctl_.reason();
  st.target_rate_rad_s = last_w_T_;
  st.base_rate_rad_s = last_w_B_;
  status_(st);
  if (!published_ || *published_ != ctl_.phase()) {
    std::fprintf(ctl_.phase() == msg::Phase::kAborted ? stderr : out_, "grapple-controller: %s at step %llu (t = %.3f s): %s\n",
                 phaseName(ctl_.phase()), static_cast<unsigned long long>(step), t, ctl_.reason().c_str());
    if (ctl_.terminal()) std::fprintf(out_, "grapple-controller: summary %s\n", ctl_.summary().dump().c_str());
    std::fflush(out_);
    std::fflush(stderr);
  }
  published_ = ctl_.phase();
}

void Core::offerCapturePlan(const msg::CapturePlan& p) {
  switch (ctl_.offerCapturePlan(participant::capturePlanFromMsg(p))) {
    case mission::Controller::Offer::kFlown:
      std::fprintf(out_, "grapple-controller: using capture plan %llu (planned at step %llu)\n",
                  static_cast<unsigned long long>(p.plan_id), static_cast<unsigned long long>(p.header.step));
      break;
    case mission::Controller::Offer::kIgnored:
      std::fprintf(out_, "grapple-controller: lockstep: capture re-plan %llu (from step %llu) not used\n",
                  static_cast<unsigned long long>(p.plan_id), static_cast<unsigned long long>(p.header.step));
      break;
    case mission::Controller::Offer::kRefused: break;
  }
}

void Core::onContact(const msg::ContactEvent& e) {
  ctl_.onContact(participant::contactFromMsg(e));
  syncStatus(e.header.step, e.header.sim_time_s);
}

void Core::begin(const msg::StepState& s) {
  state_ = &s;
  cur_time_ = s.robot.header.sim_time_s;
  const msg::Vec3& w_T = s.target.twist_I.angular_rad_s;
  const msg::Vec3& w_B = s.robot.base_twist_I.angular_rad_s;
  last_w_T_ = std::hypot(w_T[0], w_T[1], w_T[2]);
  last_w_B_ = std::hypot(w_B[0], w_B[1], w_B[2]);
  bad_ = checkRobotState(s.robot, nj_);
  if (bad_.empty()) bad_ = checkTargetState(s.target);
  if (!bad_.empty()) ctl_.abort(bad_, true);
}

void Core::takeCapture(std::uint64_t step) {
  if (!captures_.empty()) {
    const msg::CaptureEvent& e = captures_.begin()->second;
    std::string why = checkRobotState(e.robot, nj_);
    if (why.empty()) why = checkTargetState(e.target);
    if (!why.empty()) ctl_.abort(fmt::format("capture event {}: {}", e.capture_id, why), true);
    else ctl_.onCapture(participant::captureFromMsg(robot_, sc_.robot.endEffector(), e));
  }
  syncStatus(step, cur_time_);
}

void Core::takeDetumblePlan() {
  const auto it = dplans_.find(ctl_.captureId());
  if (it == dplans_.end()) return;
  const msg::DetumblePlan& p = it->second;
  const std::string why = p.rejected_reason.empty() ? checkDetumblePlan(p) : std::string();
  if (!why.empty()) ctl_.abort(why);
  else ctl_.setDetumblePlan(participant::detumblePlanFromMsg(p));
}

const msg::ActuatorCommand& Core::answer(std::uint64_t step) {
  syncStatus(step, cur_time_);
  const mission::Command& c =
      bad_.empty() ? ctl_.step(participant::robotSampleFromMsg(robot_, state_->robot),
                               participant::targetSampleFromMsg(state_->target))
                   : ctl_.stepUnusable(step, cur_time_, bad_);
  participant::commandToMsg(c, cmd_);
  return cmd_;
}

}  // namespace grapple::controller_node

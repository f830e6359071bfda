// The capture planner's decisions without a bus: capture_planner_core.hpp.
#include "capture_planner_core.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "grapple/capture/from_scenario.hpp"
#include "grapple/participant/convert.hpp"

namespace grapple::capture_node {
namespace {

using participant::quat;
using participant::vec;

void flatten(const Eigen::MatrixXd& M, std::vector<double>& out) {  // nj x N -> row-major by sample
  out.resize(static_cast<std::size_t>(M.size()));
  std::size_t k = 0;
  for (int i = 0; i < M.cols(); ++i)
    for (int j = 0; j < M.rows(); ++j) out[k++] = M(j, i);
}


// Planned joint angles at t (linear between samples) -> end-effector position (base pose of
// the robot state: the check is on the arm's tracking, the base is not commanded).
class Checker {
 public:
  Checker(const capture::Problem& p, const capture::PlanResult& r) : p_(p), r_(r) {}
  // Distance of the measured end-effector from the planned path at t [m].
  double eeError(double t, const msg::RobotState& m) const {
    const capture::PathSample s = r_.path->at(std::min(t, p_.capture_time_s), false);
    return (vec(m.ee_pose_I.position_m) - s.p_I_m).norm();
  }
  // Distance of the observed grasp point from its prediction at t [m].
  double targetError(double t, const msg::TargetState& m) const {
    const capture::TargetMotionState pred = capture::propagateTorqueFree(p_.target, p_.target_model.I_T_kgm2, t);
    return (vec(m.grasp_pose_I.position_m) - capture::graspPosition(pred, p_.target_model.p_TG_T_m)).norm();
  }

 private:
  const capture::Problem& p_;
  const capture::PlanResult& r_;
};

}  // namespace


capture::TargetMotionState targetStateFromMsg(const msg::TargetState& m) {
  capture::TargetMotionState t;
  t.time_s = m.header.sim_time_s;
  t.p_T_I_m = vec(m.pose_I.position_m);
  t.q_IT = quat(m.pose_I.orientation);
  t.v_T_I_m_s = vec(m.twist_I.linear_m_s);
  t.w_T_I_rad_s = vec(m.twist_I.angular_rad_s);
  return t;
}

msg::CapturePlan planToMsg(const capture::Problem& p, const capture::PlanResult& r, std::uint64_t plan_id,
                           const msg::Header& answers) {
  msg::CapturePlan out;
  out.header.step = answers.step;  // writer_id and seq: the bus stamps them (Writer::publish)
  out.header.sim_time_s = answers.sim_time_s;
  out.plan_id = plan_id;
  out.task = p.task == capture::TaskMode::kPose ? msg::TaskMode::kPose : msg::TaskMode::kPosition;
  out.gain = r.optimized.gain_rho;
  out.joint_count = static_cast<std::uint32_t>(p.model->nj());
  out.t_s = r.optimized.trajectory.t_s;
  flatten(r.optimized.trajectory.q_rad, out.q_rad);
  flatten(r.optimized.trajectory.qd_rad_s, out.qd_rad_s);
  flatten(r.optimized.trajectory.qdd_rad_s2, out.qdd_rad_s2);
  out.capture_time_s = p.capture_time_s;
  out.capture_q_rad = participant::stdVector(r.optimized.capture_q_rad);
  out.capture_grasp_pose_I.position_m = participant::vec3Msg(r.grasp_pose_I.translation());
  out.capture_grasp_pose_I.orientation = participant::quatMsg(Eigen::Quaterniond(r.grasp_pose_I.linear()));
  out.predicted_iem_kg = r.optimized.iem_kg;
  out.predicted_fmax_N = r.optimized.fmax_n;
  out.predicted_contact_velocity_m_s = r.optimized.v0_m_s;
  out.baseline_capture_q_rad = participant::stdVector(r.baseline.capture_q_rad);
  out.baseline_iem_kg = r.baseline.iem_kg;
  out.baseline_fmax_N = r.baseline.fmax_n;
  return out;
}

Core::Core(const scenario::Scenario& sc, std::FILE* out)
    : sc_(sc),
      popt_(capture::optionsFromScenario(sc)),
      problem_(capture::problemFromScenario(sc)),
      planner_(problem_.model, popt_),
      out_(out) {}

// Plans from the latest robot + target state; a plan unless the planner could not plan at all
// (bad problem or numerical fault: reported, retried after replan_min_interval_s).
std::optional<msg::CapturePlan> Core::plan(const std::string& why) {
  capture::Problem next = problem_;
  next.robot = participant::robotStateFromMsg(*next.model, *robot_);
  next.start_time_s = robot_->header.sim_time_s;
  next.target = targetStateFromMsg(*target_);
  if (!have_plan_) next.capture_time_s = next.start_time_s + sc_.capture.duration_s;
  const auto t0 = std::chrono::steady_clock::now();
  capture::PlanResult r = planner_.plan(next);
  const double dt_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  last_plan_sim_s_ = next.start_time_s;
  if (r.optimized.status == capture::Status::kBadProblem || r.optimized.status == capture::Status::kNumerical) {
    std::fprintf(stderr, "grapple-capture-planner: no plan (%s) at t = %.3f s: %s: %s\n", why.c_str(),
                 next.start_time_s, capture::statusName(r.optimized.status), r.message.c_str());
    return std::nullopt;
  }
  problem_ = next;
  current_ = std::move(r);
  have_plan_ = true;
  ++plans_;
  last_status_ = capture::statusName(current_.optimized.status);
  std::fprintf(out_, "grapple-capture-planner: plan %llu (%s) at t = %.3f s: capture at %.3f s, M_ie %.4f kg "
              "(baseline %.4f), F_max %.1f N, approach %.6g m/s%s, status %s, %.3f s\n",
              static_cast<unsigned long long>(plans_), why.c_str(), problem_.start_time_s, problem_.capture_time_s,
              current_.optimized.iem_kg, current_.baseline.iem_kg, current_.optimized.fmax_n,
              current_.approach_speed_m_s,
              problem_.max_contact_force_n
                  ? fmt::format(" (force limit {:.6g} N{}, {} runs)", *problem_.max_contact_force_n,
                                current_.force_limited ? "" : " not reached", current_.speed_evaluations).c_str()
                  : "",
              last_status_.c_str(), dt_s);
  std::fflush(out_);
  return planToMsg(problem_, current_, plans_, robot_->header);
}

std::optional<msg::CapturePlan> Core::onInitialState(const msg::StepState& s) {
  if (s.step_clock.mode != msg::ClockMode::kLockstep || s.header.step != 0) return std::nullopt;
  return onState(s);  // dropped as a step seen already when step 0 came on step_state first
}

std::optional<msg::CapturePlan> Core::onState(const msg::StepState& s) {
  // A step seen already: the plant re-sends the state it waits on (a restarted controller).
  if (last_step_ && s.header.step <= *last_step_) return std::nullopt;
  last_step_ = s.header.step;
  if (!done_.empty()) return std::nullopt;
  robot_ = s.robot;
  target_ = s.target;
  if (!have_plan_) {
    if (robot_->header.sim_time_s - last_plan_sim_s_ >= popt_.replan_min_interval_s) return plan("first state");
    return std::nullopt;
  }
  // Re-plan checks, not more often than allowed, never after the latch or too close to tc.
  const double t = robot_->header.sim_time_s;
  if (target_->latched) {
    done_ = "the target is latched";
  } else if (t - last_plan_sim_s_ >= popt_.replan_min_interval_s &&
             problem_.capture_time_s - t < 2.0 * (problem_.capture_time_s - current_.approach_start_time_s)) {
    done_ = fmt::format("too close to the capture at t = {:.3f} s to change the plan", problem_.capture_time_s);
  }
  if (!done_.empty()) {
    std::fprintf(out_, "grapple-capture-planner: no further plans (%s at t = %.3f s)\n", done_.c_str(), t);
    std::fflush(out_);
    return std::nullopt;
  }
  if (t - last_plan_sim_s_ < popt_.replan_min_interval_s) return std::nullopt;
  ++states_;
  const Checker check(problem_, current_);
  last_plan_sim_s_ = t;  // throttle the checks too (the target check propagates the prediction)
  const double e_ee = check.eeError(t, *robot_);
  const double e_t = check.targetError(t, *target_);
  if (e_ee > popt_.replan_ee_error_m) return plan(fmt::format("ee off the path by {:.3g} m", e_ee));
  if (e_t > popt_.replan_target_error_m) return plan(fmt::format("target off its prediction by {:.3g} m", e_t));
  return std::nullopt;
}

}  // namespace grapple::capture_node

#include "capture_planner_node.hpp"
#include "grapple/participant/one_writer.hpp"
#include "grapple/participant/acks.hpp"
#include "grapple/participant/convert.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <thread>

#include "grapple/capture/from_scenario.hpp"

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

RunSummary run(const NodeOptions& o, const std::atomic<bool>& stop) {
  const scenario::Scenario sc = scenario::loadScenario(o.scenario);
  const capture::Problem base_problem = capture::problemFromScenario(sc);
  const capture::PlannerOptions popt = capture::optionsFromScenario(sc);
  capture::Planner planner(base_problem.model, popt);

  auto participant = bus::Participant::open(o.participantOptions("capture-planner"));
  auto step_r = participant->createReader(bus::kStepState);  // robot + target state of a step
  auto plan_w = participant->createWriter(bus::kCapturePlan);

  RunSummary summary;
  std::optional<msg::RobotState> robot;
  std::optional<msg::TargetState> target;
  msg::StepState ss;
  capture::Problem problem = base_problem;
  capture::PlanResult current;
  bool have_plan = false;
  double last_plan_sim_s = -1e300;
  const auto start = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  // Plans from the latest robot + target state; publishes unless the planner could not plan
  // at all (bad problem or numerical fault: reported, retried after replan_min_interval_s).
  auto publishPlan = [&](const std::string& why) {
    capture::Problem next = problem;
    next.robot = participant::robotStateFromMsg(*next.model, *robot);
    next.start_time_s = robot->header.sim_time_s;
    next.target = targetStateFromMsg(*target);
    if (!have_plan) next.capture_time_s = next.start_time_s + sc.capture.duration_s;
    const auto t0 = std::chrono::steady_clock::now();
    capture::PlanResult r = planner.plan(next);
    const double dt_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    last_plan_sim_s = next.start_time_s;
    if (r.optimized.status == capture::Status::kBadProblem || r.optimized.status == capture::Status::kNumerical) {
      std::fprintf(stderr, "grapple-capture-planner: no plan (%s) at t = %.3f s: %s: %s\n", why.c_str(),
                   next.start_time_s, capture::statusName(r.optimized.status), r.message.c_str());
      return;
    }
    problem = next;
    current = std::move(r);
    have_plan = true;
    ++summary.plans;
    summary.last_status = capture::statusName(current.optimized.status);
    msg::CapturePlan plan = planToMsg(problem, current, summary.plans, robot->header);
    plan_w->publish(plan, plan.header.step, plan.header.sim_time_s);
    std::printf("grapple-capture-planner: plan %llu (%s) at t = %.3f s: capture at %.3f s, M_ie %.4f kg "
                "(baseline %.4f), F_max %.1f N, approach %.6g m/s%s, status %s, %.3f s\n",
                static_cast<unsigned long long>(summary.plans), why.c_str(), problem.start_time_s,
                problem.capture_time_s, current.optimized.iem_kg, current.baseline.iem_kg, current.optimized.fmax_n,
                current.approach_speed_m_s,
                problem.max_contact_force_n
                    ? fmt::format(" (force limit {:.6g} N{}, {} runs)", *problem.max_contact_force_n,
                                  current.force_limited ? "" : " not reached", current.speed_evaluations).c_str()
                    : "",
                summary.last_status.c_str(), dt_s);
    std::fflush(stdout);
  };

  // One sample per step holds both states (grapple/step_state), taken on a wait-set (the
  // vendor's wait primitive; the 100 ms slices are a deadline for the stop flag, not a poll).
  auto ws = participant->createWaitSet();
  ws->attach(*step_r);
  // States from the run's one plant only (RunSummary::foreign_samples).
  participant::OneWriter from_plant(std::string(bus::kStepState.name), "states", "the capture planner", "plant",
                                    o.strict_writers);
  const auto report = participant::stderrReport("grapple-capture-planner");
  std::string done;  // why no plan can follow any more ("" while one may)
  while (!stop) {
    const bus::ReadySet ready = ws->wait(std::chrono::milliseconds(100));
    if (!have_plan && wall() > o.wait_s) {
      throw std::runtime_error(fmt::format("no step_state within --wait-s {} s (domain {}, run id '{}')",
                                           o.wait_s, o.domain, o.run_id));
    }
    if (ready.empty()) continue;
    // Once no plan can follow (done) the states are still taken, and dropped: a reliable
    // keep-all reader that stops taking fills its history and stops acknowledging, and the
    // plant's writer then blocks. (Closing the reader instead was tried: a Fast DDS plant kept a
    // Cyclone planner's deleted reader matched at times, and blocked 1000 samples later.)
    const bool was_done = !done.empty();
    while (step_r->take(ss, std::chrono::nanoseconds(0))) {
      const bool ours = from_plant.accept(*participant, *step_r, ss.header.writer_id, report);
      summary.foreign_samples = from_plant.refused();
      if (!ours) continue;
      if (!done.empty()) continue;
      robot = ss.robot;
      target = ss.target;
      if (!have_plan) {
        if (robot->header.sim_time_s - last_plan_sim_s >= popt.replan_min_interval_s) publishPlan("first state");
        continue;
      }
      // Re-plan checks, not more often than allowed, never after the latch or too close to tc.
      if (target->latched) {
        done = "the target is latched";
        continue;
      }
      const double t = robot->header.sim_time_s;
      if (t - last_plan_sim_s < popt.replan_min_interval_s) continue;
      const double horizon = problem.capture_time_s - t;
      if (horizon < 2.0 * (problem.capture_time_s - current.approach_start_time_s)) {
        done = fmt::format("too close to the capture at t = {:.3f} s to change the plan", problem.capture_time_s);
        continue;
      }
      ++summary.states;
      const Checker check(problem, current);
      last_plan_sim_s = t;  // throttle the checks too (the target check propagates the prediction)
      const double e_ee = check.eeError(t, *robot);
      const double e_t = check.targetError(t, *target);
      if (e_ee > popt.replan_ee_error_m) {
        publishPlan(fmt::format("ee off the path by {:.3g} m", e_ee));
      } else if (e_t > popt.replan_target_error_m) {
        publishPlan(fmt::format("target off its prediction by {:.3g} m", e_t));
      }
    }
    if (!was_done && !done.empty()) {
      std::printf("grapple-capture-planner: no further plans (%s at t = %.3f s)\n", done.c_str(), robot->header.sim_time_s);
      std::fflush(stdout);
    }
  }
  participant::waitForAcknowledgments(stop.load(), *plan_w);
  return summary;
}

}  // namespace grapple::capture_node

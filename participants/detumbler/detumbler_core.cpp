// The detumbler's answers without a bus: detumbler_core.hpp.
#include "detumbler_core.hpp"

#include <fmt/core.h>

#include <cstdio>
#include <stdexcept>

#include "grapple/detumble/from_scenario.hpp"
#include "grapple/detumble/workspace.hpp"
#include "grapple/participant/convert.hpp"

namespace grapple::detumbler_node {
namespace {

using participant::quat;
using participant::vec;

}  // namespace

detumble::DetumbleProblem problemFromCapture(const scenario::Scenario& s,
                                             const msg::CaptureEvent& event, bool workspace) {
  const Eigen::Vector3d phi_s = detumble::eulerZyxFromQuaternion(quat(event.target.pose_I.orientation));
  const Eigen::Vector3d phi_dot_s =
      detumble::eulerRatesFromAngularVelocity(phi_s, vec(event.target.twist_I.angular_rad_s));
  detumble::DetumbleProblem p = detumble::problemFromScenario(s, phi_s, phi_dot_s);
  if (workspace) {
    const model::State robot = participant::robotStateFromMsg(*s.robot.model, event.robot);
    const model::PointRef ee = s.robot.endEffector();
    const detumble::GraspGeometry g = participant::graspFromMsg(*s.robot.model, ee, event.robot, event.target);
    p.workspace_ok = detumble::makeWorkspaceCheck(s.robot.model, ee, robot, g, detumble::workspaceOptionsFromScenario(s));
  }
  return p;
}

namespace {
// Why there is no plan: the solver's status and, when the workspace check is what failed, the
// first sample of the unconstrained best path that leaves the workspace and why.
std::string rejectionReason(const scenario::Scenario& s, const msg::CaptureEvent& event,
                            const detumble::DetumbleResult& r, const detumble::PsoOptions& options) {
  std::string why = fmt::format("detumble plan for capture {}: {}", event.capture_id, detumble::toString(r.status));
  // The path the swarm would fly without the workspace check, and where it leaves the workspace.
  detumble::DetumbleProblem free = problemFromCapture(s, event, false);
  const detumble::DetumbleResult fr = detumble::solveDetumble(free, options);
  if (fr.status != detumble::DetumbleStatus::kSolved) return why + " (no admissible path even without the workspace check)";
  const model::State robot = participant::robotStateFromMsg(*s.robot.model, event.robot);
  const model::PointRef ee = s.robot.endEffector();
  const detumble::GraspGeometry g = participant::graspFromMsg(*s.robot.model, ee, event.robot, event.target);
  const std::string ws = detumble::explainWorkspace(s.robot.model, ee, robot, g,
                                                    detumble::workspaceOptionsFromScenario(s), fr.path);
  return ws.empty() ? why : why + "; the best path without the check: " + ws;
}
}  // namespace

msg::DetumblePlan planToMsg(const detumble::DetumbleResult& r, std::uint64_t plan_id,
                            const msg::CaptureEvent& event) {
  msg::DetumblePlan out;
  out.header.step = event.header.step;  // writer_id and seq: the bus stamps them (Writer::publish)
  out.header.sim_time_s = event.capture_time_s;
  out.plan_id = plan_id;
  out.capture_id = event.capture_id;
  const int m = r.path.degree;
  out.degree = static_cast<std::uint32_t>(m);
  out.control_points_rad.resize(static_cast<std::size_t>(3 * (m + 1)));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j <= m; ++j)
      out.control_points_rad[static_cast<std::size_t>(i * (m + 1) + j)] = r.path.control_points(i, j);
  out.phi_f_rad = {r.phi_f_rad.x(), r.phi_f_rad.y(), r.phi_f_rad.z()};
  out.T_s = r.path.duration_s;
  out.start_time_s = event.capture_time_s;
  out.cost = r.cost;
  out.iterations = static_cast<std::uint32_t>(r.iterations);
  out.converged_iteration = static_cast<std::uint32_t>(r.converged_iteration);
  out.solve_time_s = r.solve_time_s;
  return out;
}

Core::Core(const scenario::Scenario& sc, bool workspace, std::FILE* out)
    : sc_(sc), options_(detumble::optionsFromScenario(sc)), workspace_(workspace), out_(out) {}

std::optional<msg::DetumblePlan> Core::onCapture(const msg::CaptureEvent& ev) {
  if (const auto it = answered_.find(ev.capture_id); it != answered_.end()) {
    ++republished_;  // same capture: the same plan, not a new solve
    std::fprintf(out_, "grapple-detumbler: capture %u again: plan %llu re-sent\n", ev.capture_id,
                static_cast<unsigned long long>(it->second.plan_id));
    std::fflush(out_);
    return it->second;
  }
  detumble::DetumbleResult r;
  try {
    r = detumble::solveDetumble(problemFromCapture(sc_, ev, workspace_), options_);
  } catch (const std::exception& e) {  // a bad event is reported, the node keeps running
    std::fprintf(stderr, "grapple-detumbler: capture %u: %s\n", ev.capture_id, e.what());
    return std::nullopt;
  }
  last_status_ = detumble::toString(r.status);
  if (r.status != detumble::DetumbleStatus::kSolved) {
    // Rejected before anything flies: the controller gets the reason (and aborts with it).
    const std::string why = rejectionReason(sc_, ev, r, options_);
    std::fprintf(stderr, "grapple-detumbler: capture %u at t = %.3f s: no plan: %s\n", ev.capture_id,
                 ev.capture_time_s, why.c_str());
    msg::DetumblePlan rejected = planToMsg(r, ++plans_, ev);
    rejected.rejected_reason = why;
    answered_[ev.capture_id] = rejected;
    return rejected;
  }
  ++plans_;
  msg::DetumblePlan plan = planToMsg(r, plans_, ev);
  answered_[ev.capture_id] = plan;
  std::fprintf(out_,
      "grapple-detumbler: plan %llu for capture %u at t = %.3f s: T %.4f s, cost %.6g, "
      "max |tau| (%.4f, %.4f, %.4f) N m, converged at %d of %d, %.3f s\n",
      static_cast<unsigned long long>(plan.plan_id), ev.capture_id, ev.capture_time_s, r.path.duration_s, r.cost,
      r.max_abs_torque_Nm.x(), r.max_abs_torque_Nm.y(), r.max_abs_torque_Nm.z(), r.converged_iteration, r.iterations,
      r.solve_time_s);
  std::fflush(out_);
  return plan;
}

}  // namespace grapple::detumbler_node

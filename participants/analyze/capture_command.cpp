// grapple-analyze capture [--scenario] FILE [--task position|pose] [--baseline-task position|pose] [--true-target]
//   [--gain RHO] [--rate-hz R] [--max-force N]
//   [--approach-velocity relative|inertial] [--json]
// Runs the capture planner (planners/capture) on the scenario's initial state: the optimized
// run (gain RHO, default the scenario's gain_rho) and the baseline (gain 0) on the same path.
// --max-force (or the scenario's capture.max_contact_force_n, which it overrides): the
// force-limited approach, the largest approach speed whose predicted peak stays within N.
#include "capture_command.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "grapple/capture/from_scenario.hpp"
#include "grapple/scenario/scenario.hpp"
#include "grapple/participant/number_flags.hpp"

namespace grapple::analyze {
namespace {

constexpr double kDeg = 180.0 / M_PI;

struct CaptureFlags {
  std::string scenario;
  std::string task;
  std::string baseline_task;
  std::string approach = "relative";
  double gain = 0.0;
  double rate_hz = 0.0;
  double max_force_n = 0.0;
  CLI::Option* gain_opt = nullptr;
  CLI::Option* max_force_opt = nullptr;
  CLI::Option* rate_opt = nullptr;
  bool json = false;
  bool true_target = false;
};

nlohmann::json runJson(const capture::RunResult& r) {
  nlohmann::json q = nlohmann::json::array();
  for (int j = 0; j < r.capture_q_rad.size(); ++j) q.push_back(r.capture_q_rad[j] * kDeg);
  return {
      {"status", capture::statusName(r.status)},
      {"message", r.message},
      {"gain_rho", r.gain_rho},
      {"final_joints_deg", q},
      {"m_e_kg", r.m_e_kg},
      {"iem_kg", r.iem_kg},
      {"v0_m_s", r.v0_m_s},
      {"fmax_n", r.fmax_n},
      {"final_ee_error_m", r.final_ee_error_m},
      {"final_ee_angle_error_deg", r.final_ee_angle_error_rad * kDeg},
      {"max_tracking_error_m", r.max_tracking_error_m},
      {"min_joint_margin_deg", r.min_joint_margin_rad * kDeg},
  };
}

void run(const CaptureFlags& f) {
  const scenario::Scenario s = scenario::loadScenario(f.scenario);
  capture::Problem p = capture::problemFromScenario(s);
  const auto taskOf = [](const std::string& t) { return t == "pose" ? capture::TaskMode::kPose : capture::TaskMode::kPosition; };
  if (!f.task.empty()) p.task = taskOf(f.task);
  if (!f.baseline_task.empty()) p.baseline_task = taskOf(f.baseline_task);
  if (f.true_target) {  // the paper's capture studies know the target; the planner sees the estimate
    p.target_model.mass_kg = s.target.truth.mass_kg;
    p.target_model.I_T_kgm2 = s.target.truth.I_kgm2;
  }
  if (f.gain_opt->count() > 0) {
    if (!(std::isfinite(f.gain) && f.gain >= 0.0)) throw std::invalid_argument(fmt::format("--gain must be >= 0, got {}", f.gain));
    p.gain_rho = f.gain;
  } else {
    p.gain_rho = s.capture.gain_rho;  // the baseline is always computed: compare with the scenario's gain
  }
  if (f.max_force_opt->count() > 0) {
    if (!(std::isfinite(f.max_force_n) && f.max_force_n > 0.0))
      throw std::invalid_argument(fmt::format("--max-force must be a positive finite force in N, got {}", f.max_force_n));
    p.max_contact_force_n = f.max_force_n;  // overrides capture.max_contact_force_n
    // The scenario's approach speed bounds the chosen one if the file gave it (docs/scenarios.md).
    p.approach_speed_m_s = s.capture.approach_speed_given ? s.capture.approach_speed_m_s
                                                          : std::numeric_limits<double>::infinity();
  }
  capture::PlannerOptions o = capture::optionsFromScenario(s);
  if (f.rate_opt->count() > 0) o.rate_hz = f.rate_hz;
  o.approach_velocity = f.approach == "inertial" ? capture::ApproachVelocity::kInertial
                                                 : capture::ApproachVelocity::kRelativeToGraspPoint;
  capture::Planner planner(p.model, o);
  const auto t0 = std::chrono::steady_clock::now();
  const capture::PlanResult r = planner.plan(p);
  const double plan_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.optimized.status == capture::Status::kBadProblem) throw std::invalid_argument(f.scenario + ": " + r.message);
  const nlohmann::json j = captureSummaryJson(p, r, plan_time_s);
  if (f.json) {
    fmt::print("{}\n", j.dump());
    return;
  }
  fmt::print("scenario           {}\n", f.scenario);
  fmt::print("task               {} ({} rows{}, redundancy {}); baseline: {} task\n",
             p.task == capture::TaskMode::kPose ? "pose" : "position", r.task_rows, r.planar ? ", planar" : "",
             r.redundancy, p.baseline_task.value_or(p.task) == capture::TaskMode::kPose ? "pose" : "position");
  fmt::print("capture time       {:.6g} s, grasp point [{:.4f}, {:.4f}, {:.4f}] m\n", p.capture_time_s,
             r.grasp_pose_I.translation().x(), r.grasp_pose_I.translation().y(), r.grasp_pose_I.translation().z());
  for (const char* name : {"baseline", "optimized"}) {
    const nlohmann::json& x = j[name];
    std::string q;
    for (const auto& v : x["final_joints_deg"]) q += fmt::format(" {:.2f}", v.get<double>());
    fmt::print("{:<10} rho {:<6g} [{} ] deg  M_ie {:.4f} kg  F_max {:.1f} N  ee error {:.3g} m / {:.3g} deg  "
               "margin {:.2f} deg  {}\n",
               name, x["gain_rho"].get<double>(), q, x["iem_kg"].get<double>(), x["fmax_n"].get<double>(),
               x["final_ee_error_m"].get<double>(), x["final_ee_angle_error_deg"].get<double>(),
               x["min_joint_margin_deg"].get<double>(), x["status"].get<std::string>());
  }
  if (p.max_contact_force_n)
    fmt::print("force limit        {:.6g} N: approach speed {:.6g} m/s ({}), predicted F_max {:.6g} N, {} runs\n",
               *p.max_contact_force_n, r.approach_speed_m_s,
               r.force_limited ? "the limit decides" : "the scenario's approach speed bounds it", r.optimized.fmax_n,
               r.speed_evaluations);
  fmt::print("IEM reduction      {:.1f} %\n", 100.0 * j["iem_reduction"].get<double>());
  fmt::print("F_max reduction    {:.1f} %\n", 100.0 * j["fmax_reduction"].get<double>());
  fmt::print("plan time          {:.4f} s ({} steps per run)\n", plan_time_s, r.optimized.steps);
}

}  // namespace

nlohmann::json captureSummaryJson(const capture::Problem& p, const capture::PlanResult& r, double plan_time_s) {
  const Eigen::Vector3d g = r.grasp_pose_I.translation();
  return {
      {"baseline", runJson(r.baseline)},
      {"optimized", runJson(r.optimized)},
      {"iem_reduction", 1.0 - r.optimized.iem_kg / r.baseline.iem_kg},
      {"fmax_reduction", 1.0 - r.optimized.fmax_n / r.baseline.fmax_n},
      {"plan_time_s", plan_time_s},
      {"task", p.task == capture::TaskMode::kPose ? "pose" : "position"},
      {"baseline_task", p.baseline_task.value_or(p.task) == capture::TaskMode::kPose ? "pose" : "position"},
      {"target_mass_kg", p.target_model.mass_kg},
      {"planar", r.planar},
      {"redundancy", r.redundancy},
      {"capture_time_s", p.capture_time_s},
      {"capture_point_m", {g.x(), g.y(), g.z()}},
      {"steps", r.optimized.steps},
      // The approach both runs flew (issue 15): the speed chosen under the force limit (null:
      // none), whether the limit decided it, and the optimized run's predictions.
      {"approach_speed_m_s", r.approach_speed_m_s},
      {"max_contact_force_n", p.max_contact_force_n ? nlohmann::json(*p.max_contact_force_n) : nlohmann::json(nullptr)},
      {"force_limited", r.force_limited},
      {"speed_evaluations", r.speed_evaluations},
      {"predicted_fmax_n", r.optimized.fmax_n},
      {"predicted_contact_velocity_m_s", r.optimized.v0_m_s},
  };
}

void addCaptureCommand(CLI::App& app) {
  auto f = std::make_shared<CaptureFlags>();
  CLI::App* cmd = app.add_subcommand("capture", "Plan the capture approach offline: optimized vs plain pseudo-inverse");
  cmd->add_option("scenario,--scenario", f->scenario, "Scenario YAML file")->required();
  cmd->add_option("--task", f->task, "position | pose (default: the scenario's)")->check(CLI::IsMember({"position", "pose"}));
  cmd->add_option("--baseline-task", f->baseline_task,
                  "task of the plain pseudo-inverse baseline: position | pose (default: the scenario's "
                  "capture.baseline_task, else the task)")
      ->check(CLI::IsMember({"position", "pose"}));
  f->gain_opt = cmd->add_option("--gain", f->gain, "Null-space gain rho [kg^-1 rad^2/s] (default: the scenario's gain_rho)");
  f->max_force_opt = cmd->add_option("--max-force", f->max_force_n,
                                     "Contact force limit [N] (> 0; overrides capture.max_contact_force_n): plan the "
                                     "largest approach speed whose predicted peak force stays within it, the "
                                     "scenario's approach_speed_m_s (if given) as its upper bound");
  f->rate_opt = cmd->add_option("--rate-hz", f->rate_hz, "Integration rate [Hz] (default 100)")->check(grapple::participant::kPositiveNumber);
  cmd->add_option("--approach-velocity", f->approach,
                  "relative: touch moving with the grasp point + approach speed (v0 = speed, default); "
                  "inertial: approach speed along u_n in I (capture.md §5: v0 = speed - u_n . v_tp)")
      ->check(CLI::IsMember({"relative", "inertial"}));
  cmd->add_flag("--true-target", f->true_target,
                "Plan with the target's true mass properties instead of the estimate (estimate.offset), as the "
                "papers' capture studies do");
  cmd->add_flag("--json", f->json, "Print one JSON object");
  cmd->callback([f] { run(*f); });
}

}  // namespace grapple::analyze

#include "grapple/capture/from_scenario.hpp"

#include <limits>

namespace grapple::capture {

Problem problemFromScenario(const scenario::Scenario& s) {
  Problem p;
  p.model = s.robot.model;
  // The tip sphere's centre stands for the end-effector (it carries its frame): the plant's
  // contact is between that sphere and the target, so its surface is what must touch.
  const scenario::TipSphere tip = scenario::tipSphere(s);
  p.end_effector = tip.centre;
  p.tip_radius_m = tip.radius_m;
  p.hold_base_attitude = s.capture.base_attitude_held;
  p.lower_rad = s.robot.lower_rad;
  p.upper_rad = s.robot.upper_rad;
  p.robot = s.robot.initialState();
  p.start_time_s = 0.0;
  p.target.time_s = 0.0;
  p.target.p_T_I_m = s.target.p_T_I_m;
  p.target.q_IT = s.target.q_IT;
  p.target.v_T_I_m_s = s.target.v_T_I_m_s;
  p.target.w_T_I_rad_s = s.target.w_T_I_rad_s;
  p.target_model.mass_kg = s.estimate.mass.mass_kg;
  p.target_model.I_T_kgm2 = s.estimate.mass.I_kgm2;
  p.target_model.p_TG_T_m = s.target.p_TG_T_m;
  p.target_model.u_n_T = s.target.u_n_T;
  p.target_model.q_TG = s.target.q_TG;
  p.contact_law = s.contact.law;
  p.capture_time_s = s.capture.duration_s;
  p.task = s.capture.task == scenario::TaskKind::kPose ? TaskMode::kPose : TaskMode::kPosition;
  if (s.capture.baseline_task)
    p.baseline_task = *s.capture.baseline_task == scenario::TaskKind::kPose ? TaskMode::kPose : TaskMode::kPosition;
  p.gain_rho = s.capture.optimize ? s.capture.gain_rho : 0.0;
  p.approach_speed_m_s = s.capture.approach_speed_m_s;
  // With a force limit the planner chooses the speed; the file's approach speed, if it gave one,
  // bounds it from above (docs/scenarios.md).
  p.max_contact_force_n = s.capture.max_contact_force_n;
  if (s.capture.max_contact_force_n && !s.capture.approach_speed_given)
    p.approach_speed_m_s = std::numeric_limits<double>::infinity();
  p.sample_rate_hz = s.capture.sample_rate_hz;
  return p;
}

PlannerOptions optionsFromScenario(const scenario::Scenario& s) {
  PlannerOptions o;
  if (s.capture.plan_rate_hz > 0.0) o.replan_min_interval_s = 1.0 / s.capture.plan_rate_hz;
  o.replan_ee_error_m = s.capture.replan_ee_error_m;
  o.limit_margin_rad = s.control.limit_margin_rad;  // the margin coordination control keeps too
  o.replan_target_error_m = s.capture.replan_target_error_m;
  return o;
}

}  // namespace grapple::capture

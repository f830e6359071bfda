#include "grapple/control/from_scenario.hpp"

namespace grapple::control {

namespace {
Gains gains(const scenario::Gains& g) { return Gains{g.kd_per_s, g.kp_per_s2}; }
}  // namespace

CoordinationSettings coordinationSettingsFromScenario(const scenario::Scenario& s) {
  CoordinationSettings c;
  c.base_attitude = gains(s.control.base);
  c.ee_position = gains(s.control.ee);
  c.ee_attitude = gains(s.control.ee);
  // Ours (the scenario has no key): the paper's law leaves the 7-DOF self-motion undamped and the
  // joints keep drifting after the path; 1/s stops it without touching the task (docs/control.md).
  c.nullspace_damping_per_s = 1.0;
  c.lower_rad = s.robot.lower_rad;
  c.upper_rad = s.robot.upper_rad;
  c.limit_margin_rad = s.control.limit_margin_rad;
  c.limit_gain_per_s2 = s.control.limit_gain_per_s2;
  return c;
}

JointTrackingSettings jointTrackingSettingsFromScenario(const scenario::Scenario& s) {
  JointTrackingSettings j;
  j.joints = gains(s.control.ee);
  j.base_attitude = gains(s.control.base);
  j.base = s.capture.base_attitude_held ? BaseMode::kHoldAttitude : BaseMode::kFree;  // as the plan assumed
  return j;
}

TargetMassProperties targetEstimate(const scenario::Scenario& s) {
  return TargetMassProperties{s.estimate.mass.mass_kg, s.estimate.mass.I_kgm2};
}

TargetMassProperties targetTruth(const scenario::Scenario& s) {
  return TargetMassProperties{s.target.truth.mass_kg, s.target.truth.I_kgm2};
}

}  // namespace grapple::control

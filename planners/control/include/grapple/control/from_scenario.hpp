#pragma once
// Control settings and the target estimate of a scenario (docs/scenarios.md "control",
// "estimate").
#include "grapple/control/combined_model.hpp"
#include "grapple/control/coordination.hpp"
#include "grapple/control/joint_tracking.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::control {

// control.base -> base attitude gains; control.ee -> end-effector position and attitude gains;
// nullspace_damping_per_s = 1 (ours, not the paper's: docs/control.md), pinv_damping = 0.
CoordinationSettings coordinationSettingsFromScenario(const scenario::Scenario& s);
// control.ee gains on the joints; the base free, or its attitude held (control.base gains)
// when capture.base is hold_attitude.
JointTrackingSettings jointTrackingSettingsFromScenario(const scenario::Scenario& s);
// Scenario.estimate.mass (what the controller believes) and Scenario.target.truth (the plant).
TargetMassProperties targetEstimate(const scenario::Scenario& s);
TargetMassProperties targetTruth(const scenario::Scenario& s);

}  // namespace grapple::control

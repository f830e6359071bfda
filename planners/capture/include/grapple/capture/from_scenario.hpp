#pragma once
// A capture Problem from a scenario (docs/scenarios.md, capture section): the robot and the
// target at their initial states, the ESTIMATED target mass properties (mission.md: the
// planner uses the estimate), capture at start + capture.duration_s, the scenario's task,
// gain (0 when optimize is false), approach speed and plan rate (as the output sample rate).
// capture.max_contact_force_n becomes Problem::max_contact_force_n; the approach speed is then
// its upper bound if the file gave one, else +inf (no bound).

#include "grapple/capture/planner.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::capture {

Problem problemFromScenario(const scenario::Scenario& scenario);

// Planner options from a scenario: the defaults, with replan_min_interval_s = 1 / plan_rate_hz
// and the re-plan bounds capture.replan_ee_error_m / replan_target_error_m.
PlannerOptions optionsFromScenario(const scenario::Scenario& scenario);

}  // namespace grapple::capture

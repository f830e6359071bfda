#pragma once
// grapple-analyze capture: the capture planner offline (issue 5). The JSON summary is built
// here so other tools (the launcher's report) can print the same object.

#include <nlohmann/json.hpp>

#include "grapple/capture/planner.hpp"

namespace grapple::analyze {

// {"baseline": {...}, "optimized": {...}, "iem_reduction", "fmax_reduction", "plan_time_s", ...}
// Each run: final_joints_deg, iem_kg, fmax_n, final_ee_error_m, min_joint_margin_deg, plus
// status, v0_m_s, m_e_kg, final_ee_angle_error_deg, gain_rho. Reductions are fractions,
// 1 - optimized / baseline.
nlohmann::json captureSummaryJson(const capture::Problem& problem, const capture::PlanResult& result,
                                  double plan_time_s);

}  // namespace grapple::analyze

// The full-dynamics impact experiment of the paper's Table 3 (capture.md §5, "numerical
// integration" column), run on the Bullet plant: robot at a configuration with zero system
// momentum, the end-effector moving at the approach speed along the contact normal (joint rates
// from J_f, eq. 29; the base moves as J_f implies), the target at its initial attitude and
// rates, placed so that its grasp point is `gap_m` ahead of the tip sphere; no joint torques,
// latch off; simulated until separation. `grapple-analyze impact` prints it.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "grapple/contact/contact_law.hpp"
#include "grapple/scenario/impact_prediction.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::plant {

struct ImpactExperimentOptions {
  double substep_s = 0.0;     // 0: scenario contact.substep_s
  double gap_m = 1e-7;        // initial gap between tip sphere and grasp point
  double max_time_s = 1.0;    // give up (separated = false) after this long
};

struct ImpactExperimentResult {
  bool separated = false;
  double fmax_n = 0.0;               // peak contact force [N]
  double contact_duration_s = 0.0;   // first touch to separation [s]
  double impulse_n_s = 0.0;          // integral of the force [N s]
  double v0_m_s = 0.0;               // relative normal velocity at first touch (measured)
  double exit_rate_m_s = 0.0;        // d_dot at separation (< 0)
  double iem_kg = 0.0;               // model's M_ie (eq. 14), scenario::predictImpact
  double v0_model_m_s = 0.0;         // model's v0 (approach speed + target spin at the point)
  double fmax_model_exact_n = 0.0;   // contact::peakForceExact(M_ie, v0)
  double fmax_model_closed_form_n = 0.0;
  std::uint64_t substeps = 0;        // Bullet sub-steps taken at the contact step
  double substep_s = 0.0;
  double tip_radius_m = 0.0;
  double ee_speed_error_m_s = 0.0;   // |J_f theta_dot - v u_n| of the initial joint rates
};

class Plant;

// Puts the plant in the experiment's initial state (robot at theta_rad with zero momentum and
// the tip moving at approach_speed along u_n, target gap_m ahead of the tip sphere) and returns
// the model's prediction for it. Throws as runImpactExperiment.
scenario::ImpactPrediction setUpImpact(Plant& plant, const Eigen::VectorXd& theta_rad,
                                       double approach_speed_m_s, double gap_m,
                                       double* ee_speed_error_m_s = nullptr);

// Throws scenario::ScenarioError / contact::ContactError / PlantError on bad input (joint count,
// limits, v0 <= 0, a configuration where J_f cannot produce the approach velocity).
ImpactExperimentResult runImpactExperiment(const scenario::Scenario& scenario,
                                           const Eigen::VectorXd& theta_rad,
                                           const contact::ContactLaw& law, double approach_speed_m_s,
                                           const ImpactExperimentOptions& options = {});

}  // namespace grapple::plant

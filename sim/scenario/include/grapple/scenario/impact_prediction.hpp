#pragma once
// Impact prediction for a scenario at a given arm configuration (capture.md §2-3, §5): the
// effective mass, the integrated effective mass and the contact-law peak forces, with the base
// at its scenario pose and the target at its initial state. Used by `grapple-analyze iem`.

#include <Eigen/Core>

#include "grapple/contact/contact_law.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::scenario {

struct ImpactPrediction {
  Eigen::Vector3d u_n_I = Eigen::Vector3d::UnitX();   // contact normal, into the target, in I
  Eigen::Vector3d r_tp_I = Eigen::Vector3d::Zero();   // contact point from the target CoM, in I
  double m_e_kg = 0.0;                 // end-effector effective mass along u_n (eq. 4)
  double iem_kg = 0.0;                 // integrated effective mass M_ie (eq. 14)
  double v0_m_s = 0.0;                 // relative normal approach velocity at first touch (eq. 22)
  double delta_max_m = 0.0;            // maximum deformation (eq. 20)
  double fmax_closed_form_n = 0.0;     // K delta_max^a (eq. 23)
  double fmax_exact_n = 0.0;           // exact peak of the reduced model (capture.md §3)
};

// theta_rad: the arm configuration (model joint order; size and limits are checked).
// The target's TRUE mass properties are used (the impact is physics, not the estimate).
// v0 = approach_speed + relative normal velocity of the target's contact point:
//   v0 = u_n . (v_e - v_tp),  v_e = approach_speed u_n,  v_tp = v_t + w_t x r_tp.
// Throws ScenarioError if theta has the wrong size or is outside the limits, or v0 <= 0;
// contact::ContactError if the law is invalid.
ImpactPrediction predictImpact(const Scenario& scenario, const Eigen::VectorXd& theta_rad,
                               const contact::ContactLaw& law, double approach_speed_m_s);

}  // namespace grapple::scenario

#pragma once
// Reference integrator of the reduced one-body impact (capture.md §3, eq. 16):
//   M_ie d_ddot + lambda d^a d_dot + K d^a = 0,  d(0) = 0,  d_dot(0) = v0,
// integrated with fixed-step RK4 until separation (d back to 0). A test oracle for the
// closed forms of contact_law.hpp, and the impact study of grapple-analyze; not for the plant.

#include <vector>

#include "grapple/contact/contact_law.hpp"

namespace grapple::contact {

struct ImpactOptions {
  // Steps per time scale d_max / v0 (an impact lasts about 3-10 of them). 20000 puts the RK4
  // error of the peak force near 1e-10 relative.
  int steps_per_time_scale = 20000;
  // Give up (separated = false) after this many time scales.
  double max_time_scales = 5000.0;
  // Keep every n-th RK4 step in ImpactResult::trace (0: no trace), plus the separation.
  int trace_every_steps = 0;
};

// One instant of an integrated impact (time from first touch).
struct ImpactPoint {
  double t_s = 0.0;
  double deformation_m = 0.0;
  double rate_m_s = 0.0;
  double force_n = 0.0;
};

struct ImpactResult {
  bool separated = false;          // d returned to 0 within the time budget
  double peak_force_n = 0.0;       // max F over the contact [N]
  double time_of_peak_s = 0.0;     // time of that maximum from first touch [s]
  double max_deformation_m = 0.0;  // max d [m]
  double duration_s = 0.0;         // first touch to separation [s]
  double impulse_n_s = 0.0;        // integral of F dt (trapezoid) [N s]
  double exit_velocity_m_s = 0.0;  // d_dot at separation, <= 0 [m/s]
  double restitution = 0.0;        // effective c_r = -exit velocity / v0 [-]
  long steps = 0;                  // RK4 steps taken
  std::vector<ImpactPoint> trace;  // with ImpactOptions::trace_every_steps > 0
};

// Integrates eq. 16 for one impact. Throws ContactError on bad input (see contact_law.hpp).
ImpactResult integrateImpact(const ContactLaw& law, double m_ie_kg, double v0_m_s,
                             const ImpactOptions& options = {});

}  // namespace grapple::contact

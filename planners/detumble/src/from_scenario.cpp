#include "grapple/detumble/from_scenario.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>

#include "grapple/detumble/euler.hpp"

namespace grapple::detumble {

Eigen::Vector3d eulerRatesFromAngularVelocity(const Eigen::Vector3d& phi_rad,
                                              const Eigen::Vector3d& w_I_rad_s) {
  if (!(std::abs(std::cos(phi_rad.y())) >= 1e-9))
    throw DetumbleError("detumble: capture attitude beta = " + std::to_string(phi_rad.y()) +
                        " rad is at gimbal lock; Z-Y-X Euler rates undefined");
  const Eigen::Matrix3d J = eulerRateToInertial(phi_rad);
  return J.partialPivLu().solve(w_I_rad_s);
}

DetumbleProblem problemFromScenario(const scenario::Scenario& s, const Eigen::Vector3d& phi_s_rad,
                                    const Eigen::Vector3d& phi_dot_s_rad_s) {
  const scenario::Detumble& d = s.detumble;
  DetumbleProblem p;
  p.phi_start_rad = phi_s_rad;
  p.phi_dot_start_rad_s = phi_dot_s_rad_s;
  p.inertia_B_kgm2 = s.estimate.mass.I_kgm2;
  p.torque_limit_Nm = d.torque_limit_nm;
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  if (d.capture_state) {
    shift = phi_s_rad - d.capture_state->euler_zyx_rad;
  } else if ((phi_s_rad.array() < d.final_euler_min_rad.array()).any() ||
             (phi_s_rad.array() > d.final_euler_max_rad.array()).any()) {
    shift = phi_s_rad - 0.5 * (d.final_euler_min_rad + d.final_euler_max_rad);
  }
  p.phi_f_lower_rad = d.final_euler_min_rad + shift;
  p.phi_f_upper_rad = d.final_euler_max_rad + shift;
  p.weight_time = d.w1;
  p.weight_effort = d.w2;
  p.degree = d.bezier_degree;
  return p;
}

DetumbleProblem problemFromScenarioCaptureState(const scenario::Scenario& s) {
  if (!s.detumble.capture_state)
    throw DetumbleError(s.file + ": detumble.capture_state: missing (needed for offline detumble)");
  return problemFromScenario(s, s.detumble.capture_state->euler_zyx_rad,
                             s.detumble.capture_state->euler_rates_rad_s);
}

PsoOptions optionsFromScenario(const scenario::Scenario& s) {
  const scenario::Detumble& d = s.detumble;
  PsoOptions o;
  o.particles = d.pso.particles;
  o.iterations = d.pso.iterations;
  o.c1 = d.pso.c1;
  o.c2 = d.pso.c2;
  o.w_max = d.pso.w_max;
  o.w_min = d.pso.w_min;
  o.seed = d.pso.seed;
  o.warm_start = d.pso.warm_start;
  o.duration_min_s = d.duration_min_s;
  o.duration_max_s = d.duration_max_s;
  return o;
}

}  // namespace grapple::detumble

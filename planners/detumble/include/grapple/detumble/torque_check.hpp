#pragma once
// Dense torque check of a path that provably holds between samples.
//
// Argument: on [0, T] every torque component f(t) = tau_B,i(t) is Lipschitz with constant L
// (torqueLipschitzBound). On an interval [a, b] of length h, |f(t)| <= min(|f(a)| + L (t-a),
// |f(b)| + L (b-t)) <= (|f(a)| + |f(b)| + L h) / 2. checkTorque samples the path on a uniform
// grid and bisects every interval whose bound exceeds the limit, up to a maximum depth; the
// path is certified when every final interval's bound is within the limit.
#include <Eigen/Core>

#include "grapple/detumble/bezier_path.hpp"

namespace grapple::detumble {

struct TorqueCheck {
  bool certified = false;  // upper_bound_Nm <= limit on every axis
  Eigen::Vector3d max_sampled_Nm = Eigen::Vector3d::Zero();  // largest |tau_B,i| evaluated
  Eigen::Vector3d upper_bound_Nm = Eigen::Vector3d::Zero();  // proven sup over [0, T]
  double lipschitz_Nm_s = 0.0;                               // L used
  int evaluations = 0;
};

// A bound L on |d tau_B / dt| (Euclidean, hence per axis) over the whole path. From the Bezier
// convex-hull property, sup |d^k phi_i/dt^k| <= m!/(m-k)! max_j |Delta^k P_ij| / T^k; the columns
// of the body-frame Euler-rate matrix are unit vectors, which bounds |w_B|, |w_dot_B| and
// |w_ddot_B| (derivation beside the code); tau_dot = I w_ddot + w_dot x I w + w x I w_dot.
double torqueLipschitzBound(const BezierPath& path, const Eigen::Matrix3d& inertia_B_kgm2);

// Certifies |tau_B,i(t)| <= limit_i for all t in [0, T]. intervals: initial uniform grid;
// max_depth: bisection levels allowed below it. Stops refining once a sample violates the limit.
TorqueCheck checkTorque(const BezierPath& path, const Eigen::Matrix3d& inertia_B_kgm2,
                        const Eigen::Vector3d& limit_Nm, int intervals = 64, int max_depth = 18);

}  // namespace grapple::detumble

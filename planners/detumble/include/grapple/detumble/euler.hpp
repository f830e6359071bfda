#pragma once
// Z-Y-X Euler angles phi = [alpha, beta, gamma] of the target (detumble.md §2):
// R = Rz(alpha) Ry(beta) Rx(gamma) maps target-frame vectors to the inertial frame.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace grapple::detumble {

// R_IT(phi), target (body) frame to inertial frame.
Eigen::Matrix3d rotationZyx(const Eigen::Vector3d& phi_rad);

// J_phi of detumble.md §2: w_I = J_phi(phi) phi_dot (inertial-frame rate).
Eigen::Matrix3d eulerRateToInertial(const Eigen::Vector3d& phi_rad);

// d/dt J_phi for the given angles and Euler rates.
Eigen::Matrix3d eulerRateToInertialDot(const Eigen::Vector3d& phi_rad,
                                       const Eigen::Vector3d& phi_dot_rad_s);

// Body-frame angular velocity from the Euler angles and rates: w_B = R^T J_phi phi_dot =
// (g' - sb a', cg b' + sg cb a', -sg b' + cg cb a') (only beta and gamma enter).
Eigen::Vector3d bodyRateFromEulerRates(const Eigen::Vector3d& phi_rad,
                                       const Eigen::Vector3d& phi_dot_rad_s);

// Euler's equation in the body frame (eq. 13 done in the target frame):
// tau_B = I w_B_dot + w_B x I w_B, the torque acting on the target [N m].
Eigen::Vector3d eulerTorque(const Eigen::Matrix3d& inertia_B_kgm2, const Eigen::Vector3d& w_B,
                            const Eigen::Vector3d& w_dot_B);

}  // namespace grapple::detumble

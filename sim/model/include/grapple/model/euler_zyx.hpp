// Z-Y-X Euler angles, written once (detumble.md §2; scenarios give attitudes this way):
// phi = [alpha, beta, gamma], R = Rz(alpha) Ry(beta) Rx(gamma) maps body-frame vectors to the
// inertial frame. The scenario loader, the detumble planner and the participants use these.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace grapple::model {

// The quaternion of R(phi) (scalar first, normalized).
Eigen::Quaterniond quaternionFromEulerZyx(const Eigen::Vector3d& phi_rad);

// phi of R_IT(q): alpha, gamma in (-pi, pi], beta in [-pi/2, pi/2].
Eigen::Vector3d eulerZyxFromQuaternion(const Eigen::Quaterniond& q_IT);

// R_IT(phi), body frame to inertial frame.
Eigen::Matrix3d rotationZyx(const Eigen::Vector3d& phi_rad);

// J_phi of detumble.md §2: w_I = J_phi(phi) phi_dot (inertial-frame rate).
Eigen::Matrix3d eulerRateToInertial(const Eigen::Vector3d& phi_rad);

// d/dt J_phi for the given angles and Euler rates.
Eigen::Matrix3d eulerRateToInertialDot(const Eigen::Vector3d& phi_rad, const Eigen::Vector3d& phi_dot_rad_s);

// w_I = J_phi(phi) phi_dot.
Eigen::Vector3d angularVelocityFromEulerRates(const Eigen::Vector3d& phi_rad, const Eigen::Vector3d& phi_dot_rad_s);

// Body-frame angular velocity from the Euler angles and rates: w_B = R^T J_phi phi_dot =
// (g' - sb a', cg b' + sg cb a', -sg b' + cg cb a') (only beta and gamma enter).
Eigen::Vector3d bodyRateFromEulerRates(const Eigen::Vector3d& phi_rad, const Eigen::Vector3d& phi_dot_rad_s);

}  // namespace grapple::model

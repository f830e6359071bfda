#pragma once
// Z-Y-X Euler angles phi = [alpha, beta, gamma] of the target (detumble.md §2):
// R = Rz(alpha) Ry(beta) Rx(gamma) maps target-frame vectors to the inertial frame. The
// conversions have one home, grapple/model/euler_zyx.hpp; named here for the planner's code.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grapple/model/euler_zyx.hpp"

namespace grapple::detumble {

using model::bodyRateFromEulerRates;
using model::eulerRateToInertial;
using model::eulerRateToInertialDot;
using model::eulerZyxFromQuaternion;
using model::rotationZyx;

// Euler's equation in the body frame (eq. 13 done in the target frame):
// tau_B = I w_B_dot + w_B x I w_B, the torque acting on the target [N m].
Eigen::Vector3d eulerTorque(const Eigen::Matrix3d& inertia_B_kgm2, const Eigen::Vector3d& w_B,
                            const Eigen::Vector3d& w_dot_B);

}  // namespace grapple::detumble

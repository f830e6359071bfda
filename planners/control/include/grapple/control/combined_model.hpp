#pragma once
// The robot with a captured target rigidly attached to its end-effector body, as one Model with
// the robot's coordinates (detumble.md §1, eq. 1-12).
//
// Why a merged model instead of assembling eq. 12 from H_s, J_se, J_te, H_t: with the grasp
// rigid the target is one more rigid body on the end-effector body, and eq. 12 is exactly the
// composite-rigid-body H and the Newton-Euler C of the robot whose end-effector body carries the
// target's mass properties (parallel-axis theorem). Merging once, at the latch, reuses the
// model's crba / nonlinearEffects / forwardDynamics (tested against Bullet), costs nothing per
// call, and the same helper builds the controller's estimate and a test's truth. The explicit
// eq. 12 sum is computed independently in tests/planners/control (combined_model_test.cpp).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grapple/control/types.hpp"
#include "grapple/detumble/workspace.hpp"
#include "grapple/model/model.hpp"

namespace grapple::control {

// Mass properties of a rigid target: mass and rotational inertia about its CoM in target axes T.
struct TargetMassProperties {
  double mass_kg = 0.0;
  Eigen::Matrix3d I_T_kgm2 = Eigen::Matrix3d::Zero();
};

// Throws ControlError unless mass > 0 and finite and the inertia is symmetric positive definite
// and satisfies the triangle inequality (physically realizable).
void checkTargetMass(const TargetMassProperties& target, const char* where);

// The pose of the target frame T (origin at its CoM) in the body frame of the end-effector body,
// from the grasp: T's CoM sits at -p_TE_T from the end-effector point, and R_BT = R_BE R_TE^T.
Eigen::Isometry3d targetPoseInBody(const model::PointRef& ee, const detumble::GraspGeometry& grasp);

// The robot with the target merged onto ee.body (model::ModelBuilder::addFixed, so the mass is
// lumped with the parallel-axis theorem). Same bodies, joints, limits and coordinates as the
// robot; a PointRef on the robot is valid on the result. Merged fixed links and collision
// spheres of the robot are not carried over (the controller does not need them). Allocates:
// build once, at the latch. Throws ControlError for a bad target or grasp.
model::Model combinedModel(const model::Model& robot, const model::PointRef& ee,
                           const TargetMassProperties& target,
                           const detumble::GraspGeometry& grasp);

}  // namespace grapple::control

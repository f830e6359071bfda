#pragma once
// Torque-free motion of the (estimated) target, used to predict where the grasp point is at
// the capture time (capture.md §4, issue 5). Euler's equations in the body frame,
//   I w_dot = -w x I w,   q_dot = 1/2 q (x) [0, w],
// integrated with fixed-step RK4 on [q_IT; w_T_T]; the quaternion is renormalized after every
// step. The CoM moves on a straight line (no external force).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace grapple::capture {

// The target's rigid-body state at one instant (all in I unless the name says otherwise).
struct TargetMotionState {
  double time_s = 0.0;
  Eigen::Vector3d p_T_I_m = Eigen::Vector3d::Zero();        // CoM position
  Eigen::Quaterniond q_IT = Eigen::Quaterniond::Identity();  // T -> I
  Eigen::Vector3d v_T_I_m_s = Eigen::Vector3d::Zero();      // CoM velocity
  Eigen::Vector3d w_T_I_rad_s = Eigen::Vector3d::Zero();    // angular velocity in I
};

// Settings of the propagation (style.md 8: apart from the problem).
struct PropagationOptions {
  double max_step_s = 0.01;  // RK4 step bound; the step is (t1 - t0) / ceil((t1 - t0) / max_step_s)
};

// State at time t1_s (t1_s may be before state.time_s: then it integrates backwards).
// I_T_kgm2: inertia about the CoM in T axes (only its ratios matter for the attitude).
TargetMotionState propagateTorqueFree(const TargetMotionState& state,
                                      const Eigen::Matrix3d& I_T_kgm2, double t1_s,
                                      const PropagationOptions& options = {});

// Grasp point G (offset p_TG_T from the CoM, in T) position and velocity in I.
Eigen::Vector3d graspPosition(const TargetMotionState& s, const Eigen::Vector3d& p_TG_T_m);
Eigen::Vector3d graspVelocity(const TargetMotionState& s, const Eigen::Vector3d& p_TG_T_m);

}  // namespace grapple::capture

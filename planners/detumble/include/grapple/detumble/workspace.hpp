#pragma once
// The workspace check of eq. 27 on the robot model's inverse kinematics: along the detumbling
// path the end-effector must reach the pose that keeps the grasp rigid while the target turns
// to phi(t), with the base held at its capture pose, within the joint limits.
//
// Reference (detumble.md §4, eq. 25-26): X_IE_d(t) = [R_t(phi) R_TE, r_t^s + R_t(phi) p_TE_T],
// the target's centre of mass held at its capture position r_t^s. Two approximations, both
// stated in docs/detumble.md: the base is held at its capture pose (coordination control holds
// its attitude; the drift of its position, about m_t / m_total of the grasp point's motion, is
// neglected here) and the combined system's centre of mass motion is ignored.
//
// Sampling: the path is checked at N + 1 uniform samples in s, N chosen so that no Euler angle
// moves by more than max_angle_step_rad between samples (bound from the Bezier hull,
// |dphi/ds| <= m max_j |P_j+1 - P_j|), hence the end-effector moves by at most about
// |p_TE| max_angle_step_rad between samples. Each sample is solved by inverseKinematicsPose
// warm-started from the previous sample's solution (the first from the capture
// configuration); a sample fails when the IK does not converge (the pose is out of reach with
// the joints clamped to their limits) or a joint jumps by more than max_joint_step_rad (another
// IK branch: the arm could not follow continuously).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>

#include "grapple/detumble/problem.hpp"
#include "grapple/model/model.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::detumble {

// The rigid grasp, in the target frame at the capture instant.
struct GraspGeometry {
  Eigen::Vector3d p_T_I_m = Eigen::Vector3d::Zero();   // target CoM at capture (r_t^s)
  Eigen::Vector3d p_TE_T_m = Eigen::Vector3d::Zero();  // end-effector point from the CoM, in T
  Eigen::Matrix3d R_TE = Eigen::Matrix3d::Identity();  // end-effector frame in the target frame
  // Target CoM velocity just after the capture impulse. The paper holds the CoM at r_t^s
  // (eq. 25-26), i.e. assumes it at rest; the impact pushes it (about 2 cm/s in wang7dof-20),
  // so the reference brings it to rest with the path's own boundary conditions (ours; see
  // targetComReference).
  Eigen::Vector3d v_T_I_m_s = Eigen::Vector3d::Zero();
};

// Reference of the target's centre of mass along a detumbling path of degree m and duration T,
// s = t / T: the same boundary conditions as each Euler angle (eq. 18: start position and
// velocity, final velocity and acceleration zero) with the fewest control points, i.e.
// P_0 = p_T, P_1..P_m = p_T + (T/m) v_T:
//   p(t) = p_T + (T/m) v_T (1 - (1-s)^m),  v(t) = v_T (1-s)^(m-1),  a(t) = -(m-1)/T v_T (1-s)^(m-2);
// at rest at p_T + (T/m) v_T after T. v_T = 0: the paper's r_t^s held.
struct ComReference {
  Eigen::Vector3d p_I_m, v_I_m_s, a_I_m_s2;
};
ComReference targetComReference(const BezierPath& path, const GraspGeometry& grasp, double t_s);

struct WorkspaceOptions {
  double max_angle_step_rad = 0.01;
  double max_joint_step_rad = 0.5;
  model::IkOptions ik{.max_iterations = 100, .tolerance_m = 1e-6, .tolerance_rad = 1e-6};
  double ik_accept_error = 1e-4;  // a sample is reached when the IK's final error is below this
  int max_samples = 2000;
  // Joint limits the path must keep clear of by limit_margin_rad (the controller's, scenario
  // control.limit_margin_deg): a sample whose solution has a joint inside the margin fails. A
  // joint that starts inside it may not go deeper than it starts (less 0.01 rad). Empty: the
  // model's limits are only those the IK clamps to.
  Eigen::VectorXd lower_rad, upper_rad;
  double limit_margin_rad = 0.0;
};

// The scenario's effective joint limits and control.limit_margin_deg, default IK settings.
WorkspaceOptions workspaceOptionsFromScenario(const scenario::Scenario& s);

// The grasp measured on the robot at the latch: the end-effector pose from forward kinematics
// of robot_at_capture, the target CoM at p_T_I_m with attitude phi_s.
GraspGeometry graspFromRobot(const model::Model& model, const model::PointRef& ee,
                             const model::State& robot_at_capture, const Eigen::Vector3d& p_T_I_m,
                             const Eigen::Vector3d& phi_s_rad,
                             const Eigen::Vector3d& v_T_I_m_s = Eigen::Vector3d::Zero());

// Offline (no capture event): the scenario's grasp (rho_tg = target.p_TG_T_m, grasp rotation
// target.q_TG) with the grasp point placed at the end-effector point of the scenario's initial
// configuration, target attitude phi_s.
GraspGeometry graspFromScenario(const scenario::Scenario& s, const Eigen::Vector3d& phi_s_rad);

// Number of sample intervals the check uses for a path (see above).
int workspaceSamples(const BezierPath& path, const WorkspaceOptions& options);

// The hook for DetumbleProblem::workspace_ok. It owns a copy of everything it needs (the model
// is shared), allocates its IK data once, and is not thread-safe (one hook per solver).
WorkspaceCheck makeWorkspaceCheck(std::shared_ptr<const model::Model> model, model::PointRef ee,
                                  model::State robot_at_capture, GraspGeometry grasp,
                                  WorkspaceOptions options = {});

// Why a path fails the same check ("" when it passes): the first sample that fails, its time,
// and the joint and limit or the IK error, e.g. "at t = 1.23 s of 2.05 s joint 'j4' would be at
// 2.91 rad, inside the 0.175 rad margin of its upper limit 2.97 rad".
std::string explainWorkspace(std::shared_ptr<const model::Model> model, model::PointRef ee,
                             model::State robot_at_capture, GraspGeometry grasp,
                             WorkspaceOptions options, const BezierPath& path);

}  // namespace grapple::detumble

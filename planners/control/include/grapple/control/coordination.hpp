#pragma once
// Coordination control after capture (detumble.md §4, eq. 33-44; Wang et al. 2018, Section 4):
// hold the base attitude, make the end-effector (and so the rigidly grasped target) follow the
// detumbling path, leave the base translation free.
//
// Frames and coordinates (docs/model.md): robot generalized velocity psi_s_dot =
// [v_B_I; w_B_I; theta_dot], all base components in I, v_B of the base link frame origin.
// End-effector twist x_e_dot = J psi_s_dot = [r_e_dot_I; w_E_I] (J rows [lin; ang], J = [J_b J_m]).
// Task velocities psi_dot = [v_B_I; w_B_I; r_e_dot_I; w_E_I] (12).
//
// The law, per call:
//  1. H, C of the combined model (robot + ESTIMATED target merged onto the end-effector body,
//     combined_model.hpp) at the measured state: eq. 12.
//  2. theta_ddot = J_m^+ (x_e_ddot - J_dot psi_s_dot - J_b x_b_ddot) + N z (eq. 33), so
//     psi_s_ddot = A psi_ddot + b with A = [[E6, 0], [-J_m^+ J_b, J_m^+]]; D_s = H A,
//     c_s' = C + H b (eq. 34-36). J_m^+ = J_m^T (J_m J_m^T + lambda^2 E)^-1 (lambda = 0: the
//     paper's pseudo-inverse). z = -k_null theta_dot damps self-motion (0: the paper's law)
//     plus a push away from a joint limit inside its margin (ours, CoordinationSettings),
//     N = E - J_m^+ J_m: the task is untouched, the redundancy keeps the joints off their limits.
//  3. u_s = [0_3; tau_b; tau_m] (eq. 37); the first three rows of D_s psi_ddot + c_s' = u_s give
//     v_B_dot = -D11^-1 (D12 psi_bar_ddot + c1), leaving D_bar psi_bar_ddot + c_bar = tau_bar,
//     D_bar = D22 - D21 D11^-1 D12, c_bar = c2 - D21 D11^-1 c1 (eq. 39-41),
//     psi_bar = [w_B; r_e; w_E] (9), tau_bar = [tau_b_I; tau_m] (3 + nj).
//  4. tau_bar = c_bar + D_bar y (eq. 42), y (eq. 43) =
//       [ w_B_dot_d + Kbd (w_B_d - w_B) + Kbp d_eps_b ;        w_B_d = w_B_dot_d = 0
//         r_e_ddot_d + Krd (r_e_dot_d - r_e_dot) + Krp (r_e_d - r_e) ;
//         w_E_dot_d + Ked (w_E_d - w_E) + Kep d_eps_e ],
//     d_eps from q_d (x) q^-1 (eq. 44), in I.
// With the estimate equal to the truth, the true system then has exactly psi_bar_ddot = y
// (tests/planners/control, FeedbackLinearization).
//
// Reference from the detumbling path (eq. 25-26), grasp rigid, the target CoM r_t(t) from
// detumble::targetComReference (held at its capture position r_t^s = grasp.p_T_I_m as in the
// paper when it was at rest; brought to rest along the path when the impact pushed it):
//   R_T(t) = R_zyx(phi(t)),  r_e_d = r_t + R_T p_TE_T,  R_E_d = R_T R_TE (q_e_d = q(phi) (x) q_TE),
//   w_E_d = w_T_I = J_phi phi_dot,  w_E_dot_d = J_phi_dot phi_dot + J_phi phi_ddot,
//   r_e_dot_d = r_t_dot + w_T x (R_T p_TE_T),
//   r_e_ddot_d = r_t_ddot + w_T_dot x (R_T p_TE_T) + w_T x (w_T x R_T p_TE_T).
// After T the path is at rest at its final attitude (the reference holds it).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grapple/control/combined_model.hpp"
#include "grapple/control/types.hpp"
#include "grapple/detumble/bezier_path.hpp"
#include "grapple/detumble/workspace.hpp"
#include "grapple/model/model.hpp"

namespace grapple::control {

using Vector9d = Eigen::Matrix<double, 9, 1>;

// Gains (eq. 43) and the two choices the paper leaves open. Gains never share a struct with
// state (style.md 8).
struct CoordinationSettings {
  Gains base_attitude;  // Kbd, Kbp
  Gains ee_position;    // Krd, Krp
  Gains ee_attitude;    // Ked, Kep
  double pinv_damping = 0.0;             // lambda of J_m^+ (0: plain pseudo-inverse, eq. 33)
  double nullspace_damping_per_s = 0.0;  // k_null (0: the paper's law, self-motion undamped)
  // Joint-limit avoidance through the self-motion (ours): a joint within limit_margin_rad of
  // a limit gets z_j += limit_gain_per_s2 * (margin - distance) away from it. Empty limits (or
  // gain 0): off. Sized nj when set.
  Eigen::VectorXd lower_rad, upper_rad;
  double limit_margin_rad = 0.0;
  double limit_gain_per_s2 = 0.0;
};

// What the controller believes about the captured system; built once at the latch (allocates).
// Immutable afterwards (Drake build-then-freeze).
class CoordinationModel {
 public:
  // robot: the robot alone; ee: its end-effector point and frame (scenario Robot::endEffector());
  // estimate: the target's estimated mass properties; grasp: measured at the latch
  // (detumble::graspFromRobot). Throws ControlError for a bad estimate or grasp.
  CoordinationModel(const model::Model& robot, const model::PointRef& ee,
                    const TargetMassProperties& estimate, const detumble::GraspGeometry& grasp);

  const model::Model& combined() const { return combined_; }  // robot + estimate, merged
  const model::PointRef& endEffector() const { return ee_; }
  const TargetMassProperties& estimate() const { return estimate_; }
  const detumble::GraspGeometry& grasp() const { return grasp_; }
  int nj() const { return combined_.nj(); }
  int nv() const { return combined_.nv(); }

 private:
  model::Model combined_;
  model::PointRef ee_;
  TargetMassProperties estimate_;
  detumble::GraspGeometry grasp_;
};

// The reference: the detumbling path (time t measured from its start, the latch) and the base
// attitude to hold (the attitude at the latch).
struct CoordinationReference {
  detumble::BezierPath path;
  Eigen::Quaterniond q_IB_d = Eigen::Quaterniond::Identity();
};

// Desired end-effector motion at one time (eq. 25-26), in I.
struct EndEffectorReference {
  Eigen::Vector3d p_E_I_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_IE = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_E_I_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_E_I_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_E_I_m_s2 = Eigen::Vector3d::Zero();  // classical acceleration of the point
  Eigen::Vector3d w_dot_E_I_rad_s2 = Eigen::Vector3d::Zero();
};

// The reference of the rigid grasp at time t (no allocation).
EndEffectorReference endEffectorReference(const detumble::BezierPath& path,
                                          const detumble::GraspGeometry& grasp, double t_s);

// Per-call workspace, allocated once from the model; no allocation in coordinationControl.
struct CoordinationData {
  explicit CoordinationData(const CoordinationModel& model);

  model::Data dyn;              // H, C, kinematics of the combined model
  Eigen::MatrixXd J;            // 6 x nv end-effector Jacobian
  Eigen::MatrixXd J_m_pinv;     // nj x 6
  Eigen::MatrixXd A;            // nv x 12 (eq. 34)
  Eigen::VectorXd b;            // nv
  Eigen::MatrixXd D_s;          // nv x 12 (eq. 36)
  Eigen::VectorXd c_s;          // nv
  Eigen::MatrixXd D_bar;        // (nv - 3) x 9 (eq. 41)
  Eigen::VectorXd c_bar;        // nv - 3
  Eigen::MatrixXd N;            // nj x nj null-space projector
  Eigen::VectorXd z;            // nj
  Eigen::VectorXd psi_s_dot;    // nv

  // Outputs of the last call.
  Eigen::VectorXd u;            // generalized force [0_3; tau_b_I; tau_m], nv (eq. 37)
  Vector9d y = Vector9d::Zero();  // commanded [w_B_dot; r_e_ddot; w_E_dot] (eq. 43)

  Eigen::MatrixXd J_m_work;     // 6 x nj
};

// Diagnostics of one call (fixed size).
struct CoordinationResult {
  ControlStatus status = ControlStatus::kOk;
  EndEffectorReference reference;
  Eigen::Vector3d e_p_E_I_m = Eigen::Vector3d::Zero();    // r_e_d - r_e
  Eigen::Vector3d d_eps_E_I = Eigen::Vector3d::Zero();    // ee quaternion error (eq. 44)
  Eigen::Vector3d d_eps_B_I = Eigen::Vector3d::Zero();    // base quaternion error
  Eigen::Vector3d e_v_E_I_m_s = Eigen::Vector3d::Zero();  // r_e_dot_d - r_e_dot
  Eigen::Vector3d e_w_E_I_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d tau_B_I_Nm = Eigen::Vector3d::Zero();   // base torque about the base point
};

// Fills data.u (and data.y) for the state at time t_s since the start of the path. Throws
// ControlError for a bad state (sizes, non-finite values) or settings (negative gains);
// a singular inertia or Jacobian returns the status with data.u = 0.
CoordinationResult coordinationControl(const CoordinationModel& model,
                                       const CoordinationSettings& settings,
                                       const CoordinationReference& reference,
                                       CoordinationData& data, const model::State& state,
                                       double t_s);

// z_j of the joint-limit push (0 outside the margin); rad/s^2.
double limitPush(const CoordinationSettings& settings, int joint, double theta_rad);

// Throws ControlError for negative or non-finite gains or damping, or limits of a wrong size.
void checkSettings(const CoordinationSettings& settings);

}  // namespace grapple::control

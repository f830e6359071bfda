#pragma once
// Pre-capture joint-space tracking (mission.md APPROACH) and a hold law, by computed torque on
// the free-floating dynamics H phi_ddot + C = u (capture.md §1, eq. 1).
//
// The base never gets a force. Two base modes:
//  * kFree (default; the capture planner's reference assumes a free base, capture.md §4):
//    u = [0_6; tau_m]. Split phi_ddot = [x_b_ddot; theta_ddot]; the base rows give
//    x_b_ddot = -H_b^-1 (H_bm a + C_b), so
//      tau_m = (H_m - H_mb H_b^-1 H_bm) a + C_m - H_mb H_b^-1 C_b
//    makes theta_ddot = a exactly, a = theta_ddot_d + Kd (theta_dot_d - theta_dot) + Kp (theta_d - theta).
//  * kHoldAttitude: u = [0_3; tau_b; tau_m]; the base angular acceleration is prescribed too,
//    w_B_dot = Kbd (0 - w_B) + Kbp d_eps_b (eq. 43-44 with w_B_d = 0 and the attitude q_IB_d),
//    and only the base translation is eliminated (as eq. 40).
// In both, theta_ddot = a holds exactly when the model is the truth (tests).
//
// The model is whatever is being moved: the robot alone before capture, or a combined model
// (combined_model.hpp) when holding with a target attached.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grapple/control/types.hpp"
#include "grapple/model/model.hpp"

namespace grapple::control {

enum class BaseMode { kFree, kHoldAttitude };

struct JointTrackingSettings {
  Gains joints;                    // Kd, Kp on every joint
  BaseMode base = BaseMode::kFree;
  Gains base_attitude;             // used by kHoldAttitude
};

// Reference at one instant: the caller fills it (same sizes every call: no allocation).
struct JointReference {
  Eigen::VectorXd theta_rad, theta_dot_rad_s, theta_ddot_rad_s2;  // nj each
  Eigen::Quaterniond q_IB_d = Eigen::Quaterniond::Identity();     // kHoldAttitude only
};

// Per-call workspace; allocated once from the model.
struct JointTrackingData {
  explicit JointTrackingData(const model::Model& model);
  model::Data dyn;
  using VectorF = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
  using MatrixF = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  Eigen::VectorXd a_p;    // prescribed accelerations (the coordinates that get a force)
  VectorF qdd_f;          // accelerations of the eliminated base coordinates (3 or 6)
  VectorF rhs_f;
  MatrixF H_ff;
  Eigen::LLT<MatrixF> llt_ff;
  Eigen::VectorXd zero_nj;
  // Outputs of the last call.
  Eigen::VectorXd u;           // generalized force, nv: [0_3; tau_b_I or 0; tau_m]
  Eigen::VectorXd theta_ddot;  // the commanded joint accelerations a
};

struct JointTrackingResult {
  ControlStatus status = ControlStatus::kOk;
  Eigen::Vector3d d_eps_B_I = Eigen::Vector3d::Zero();  // kHoldAttitude
  double max_abs_theta_error_rad = 0.0;                 // |theta_d - theta|_inf
};

// Fills data.u. Throws ControlError for a bad state, reference sizes, non-finite reference or
// negative gains; a non-positive-definite inertia returns kSingularInertia with data.u = 0.
JointTrackingResult jointTrackingControl(const model::Model& model,
                                         const JointTrackingSettings& settings,
                                         JointTrackingData& data, const model::State& state,
                                         const JointReference& reference);

// The hold law (SAFE / idle): joints brought to rest at theta_hold_rad,
// a = -Kd theta_dot + Kp (theta_hold - theta); with Kp = 0 a pure zero-rate hold (damping
// only). Base as settings.base (q_IB_d for kHoldAttitude).
JointTrackingResult holdControl(const model::Model& model, const JointTrackingSettings& settings,
                                JointTrackingData& data, const model::State& state,
                                const Eigen::Ref<const Eigen::VectorXd>& theta_hold_rad,
                                const Eigen::Quaterniond& q_IB_d = Eigen::Quaterniond::Identity());

}  // namespace grapple::control

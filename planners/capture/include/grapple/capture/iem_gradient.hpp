#pragma once
// The integrated effective mass g(theta) = M_ie (capture.md §2, eq. 4 and 14) and its gradient
// with respect to the joint angles, for the null-space descent of eq. 28-31.
//
// g depends on the whole configuration (base pose and joints). The gradient is the partial
// derivative in theta with the base pose held: the base pose is not a function of theta for a
// free-floating robot (nonholonomic), and the descent only ever moves theta.
//
// Analytic form (ours). With w = J_v^T u, x = H^-1 w and s = w^T x = 1/m_e,
//   ds/dtheta_k = 2 u^T (dJ_v/dtheta_k) x - x^T (dH/dtheta_k) x,
// and both terms come from rotating the subtree of joint k about its axis S_k:
//   x^T dH/dtheta_k x = -2 h_k^T (S_k x V_parent(k))   (h_k: spatial momentum of the subtree
//                                                         of k for the velocity x)
//   u^T dJ_v/dtheta_k x = u . (b_k x D + w_parent x s_p)   (point in the subtree; D the part of
//                                                         the point's velocity due to joints
//                                                         at or below k, s_p = a_k + b_k x r)
// M_ie = 1 / (c + 1/m_t + s) with c = -u^T [r]x I_t^-1 [r]x u, so dM_ie = -M_ie^2 ds.

#include <Eigen/Core>
#include <vector>

#include "grapple/model/model.hpp"

namespace grapple::capture {

// The target side of eq. 14, all at the capture instant, in I.
struct IemTarget {
  double mass_kg = 1.0;
  Eigen::Matrix3d I_t_I_kgm2 = Eigen::Matrix3d::Identity();  // about the CoM, in I axes
  Eigen::Vector3d r_tp_I_m = Eigen::Vector3d::Zero();        // contact point from the CoM
  Eigen::Vector3d u_n_I = Eigen::Vector3d::UnitX();          // unit contact normal
};

// Buffers of the analytic gradient, allocated once per model.
struct IemWorkspace {
  explicit IemWorkspace(const model::Model& model);
  std::vector<model::Vector6d> V;   // body twists for the velocity x
  std::vector<model::Vector6d> h;   // subtree momenta for the velocity x
  std::vector<char> on_path;        // body is an ancestor of (or is) the point's body
  model::State scratch;             // finite differences perturb a copy
};

// M_ie at the state (eq. 4, 14). Runs crba. NaN if H is not positive definite.
double integratedEffectiveMassAt(const model::Model& model, model::Data& data,
                                 const model::State& state, const model::PointRef& point,
                                 const IemTarget& target);

// Analytic gradient dM_ie/dtheta into grad_nj (base pose held); returns M_ie. Runs crba;
// fills data.H, data.llt, data.J, data.x_nv, data.w_nv and ws.V, ws.h. No allocation.
double iemGradientAnalytic(const model::Model& model, model::Data& data, IemWorkspace& ws,
                           const model::State& state, const model::PointRef& point,
                           const IemTarget& target, Eigen::Ref<Eigen::VectorXd> grad_nj);

// The same from data already filled by crba for this state (no kinematics pass): the planner
// calls it after the generalized Jacobian. Overwrites data.J (same point), data.llt, data.w_nv,
// data.x_nv; leaves data.H, data.X untouched.
double iemGradientFromDynamics(const model::Model& model, model::Data& data, IemWorkspace& ws,
                               const model::PointRef& point, const IemTarget& target,
                               Eigen::Ref<Eigen::VectorXd> grad_nj);

// The last part of both: with data.J (the point's Jacobian), data.w_nv = J_v^T u and
// data.x_nv = H^-1 w already filled for the state (the planner solves with H's blocks).
double iemGradientFromVelocity(const model::Model& model, model::Data& data, IemWorkspace& ws,
                               const model::PointRef& point, const IemTarget& target,
                               Eigen::Ref<Eigen::VectorXd> grad_nj);

// Central finite differences with step h_rad; returns M_ie at the state. 2 nj + 1 crba runs.
double iemGradientCentral(const model::Model& model, model::Data& data, IemWorkspace& ws,
                          const model::State& state, const model::PointRef& point,
                          const IemTarget& target, double h_rad,
                          Eigen::Ref<Eigen::VectorXd> grad_nj);

}  // namespace grapple::capture

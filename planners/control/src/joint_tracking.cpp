#include "grapple/control/joint_tracking.hpp"

#include <cmath>
#include <fmt/format.h>

namespace grapple::control {

JointTrackingData::JointTrackingData(const model::Model& model)
    : dyn(model),
      a_p(Eigen::VectorXd::Zero(model.nv())),
      qdd_f(VectorF::Zero(6)),
      rhs_f(VectorF::Zero(6)),
      H_ff(MatrixF::Identity(6, 6)),
      llt_ff(6),
      zero_nj(Eigen::VectorXd::Zero(model.nj())),
      u(Eigen::VectorXd::Zero(model.nv())),
      theta_ddot(Eigen::VectorXd::Zero(model.nj())) {}

namespace {

void checkVector(const Eigen::Ref<const Eigen::VectorXd>& v, int n, const char* where,
                 const char* name) {
  if (v.size() != n)
    throw ControlError(fmt::format("{}: {} has {} entries, the model has {} joints", where, name,
                                   v.size(), n));
  if (!v.allFinite()) throw ControlError(fmt::format("{}: {} is not finite", where, name));
}

// Computed torque with the first k coordinates force-free (k = 6: free base; k = 3: base
// translation free, attitude prescribed).
JointTrackingResult track(const model::Model& m, const JointTrackingSettings& s,
                          JointTrackingData& d, const model::State& state,
                          const Eigen::Ref<const Eigen::VectorXd>& theta_d,
                          const Eigen::Ref<const Eigen::VectorXd>& theta_dot_d,
                          const Eigen::Ref<const Eigen::VectorXd>& theta_ddot_d,
                          const Eigen::Quaterniond& q_IB_d, const char* where) {
  checkState(m, state, where);
  checkGains(s.joints, where, "joints");
  checkGains(s.base_attitude, where, "base_attitude");
  const int nj = m.nj(), nv = m.nv();
  if (d.u.size() != nv || d.theta_ddot.size() != nj)
    throw ControlError(fmt::format("{}: data was built for another model", where));
  checkVector(theta_d, nj, where, "theta_rad");
  checkVector(theta_dot_d, nj, where, "theta_dot_rad_s");
  checkVector(theta_ddot_d, nj, where, "theta_ddot_rad_s2");
  if (!q_IB_d.coeffs().allFinite() || !(q_IB_d.norm() > 0.5))
    throw ControlError(fmt::format("{}: q_IB_d is not a unit quaternion", where));

  JointTrackingResult res;
  d.u.setZero();
  d.theta_ddot = theta_ddot_d;
  d.theta_ddot.noalias() += s.joints.kd_per_s * (theta_dot_d - state.theta_dot_rad_s);
  d.theta_ddot.noalias() += s.joints.kp_per_s2 * (theta_d - state.theta_rad);
  res.max_abs_theta_error_rad = nj > 0 ? (theta_d - state.theta_rad).cwiseAbs().maxCoeff() : 0.0;

  const int k = s.base == BaseMode::kFree ? 6 : 3;
  const int np = nv - k;
  if (s.base == BaseMode::kHoldAttitude) {
    res.d_eps_B_I = quaternionErrorVector(q_IB_d, state.q_IB);
    d.a_p.head<3>() = -s.base_attitude.kd_per_s * state.w_B_I + s.base_attitude.kp_per_s2 * res.d_eps_B_I;
    d.a_p.segment(3, nj) = d.theta_ddot;
  } else {
    d.a_p.head(nj) = d.theta_ddot;
  }

  model::computeDynamics(m, d.dyn, state);
  const Eigen::MatrixXd& H = d.dyn.H;
  const Eigen::VectorXd& C = d.dyn.C;
  // Force-free rows: H_ff qdd_f + H_fp a_p + C_f = 0.
  d.H_ff = H.topLeftCorner(k, k);
  d.llt_ff.compute(d.H_ff);
  if (d.llt_ff.info() != Eigen::Success) {
    res.status = ControlStatus::kSingularInertia;
    return res;
  }
  d.rhs_f = -C.head(k);
  d.rhs_f.noalias() -= H.block(0, k, k, np) * d.a_p.head(np);
  d.qdd_f = d.llt_ff.solve(d.rhs_f);
  // Forced rows: u_p = H_pf qdd_f + H_pp a_p + C_p.
  d.u.tail(np) = C.tail(np);
  d.u.tail(np).noalias() += H.block(k, 0, np, k) * d.qdd_f;
  d.u.tail(np).noalias() += H.block(k, k, np, np) * d.a_p.head(np);
  if (!d.u.allFinite()) {
    d.u.setZero();
    res.status = ControlStatus::kSingularInertia;
  }
  return res;
}

}  // namespace

JointTrackingResult jointTrackingControl(const model::Model& model,
                                         const JointTrackingSettings& settings,
                                         JointTrackingData& data, const model::State& state,
                                         const JointReference& r) {
  return track(model, settings, data, state, r.theta_rad, r.theta_dot_rad_s, r.theta_ddot_rad_s2,
               r.q_IB_d, "jointTrackingControl");
}

JointTrackingResult holdControl(const model::Model& model, const JointTrackingSettings& settings,
                                JointTrackingData& data, const model::State& state,
                                const Eigen::Ref<const Eigen::VectorXd>& theta_hold_rad,
                                const Eigen::Quaterniond& q_IB_d) {
  return track(model, settings, data, state, theta_hold_rad, data.zero_nj, data.zero_nj, q_IB_d,
               "holdControl");
}

}  // namespace grapple::control

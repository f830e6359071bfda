#include "grapple/control/coordination.hpp"

#include <Eigen/LU>
#include <cmath>
#include <fmt/format.h>

#include "grapple/detumble/euler.hpp"

namespace grapple::control {

namespace {
constexpr int kTask = 12;      // psi = [v_B; w_B; r_e; w_E]
constexpr int kReduced = 9;    // psi_bar = [w_B; r_e; w_E] (eq. 40)
// Below this reciprocal condition number J_m J_m^T or D11 counts as singular.
constexpr double kMinRcond = 1e-12;
}  // namespace

void checkSettings(const CoordinationSettings& s) {
  checkGains(s.base_attitude, "CoordinationSettings", "base_attitude");
  checkGains(s.ee_position, "CoordinationSettings", "ee_position");
  checkGains(s.ee_attitude, "CoordinationSettings", "ee_attitude");
  if (!(std::isfinite(s.pinv_damping) && s.pinv_damping >= 0.0))
    throw ControlError(fmt::format("CoordinationSettings: pinv_damping = {} (must be finite and >= 0)",
                                   s.pinv_damping));
  if (!(std::isfinite(s.nullspace_damping_per_s) && s.nullspace_damping_per_s >= 0.0))
    throw ControlError(fmt::format(
        "CoordinationSettings: nullspace_damping_per_s = {} (must be finite and >= 0)",
        s.nullspace_damping_per_s));
  if (s.lower_rad.size() != s.upper_rad.size())
    throw ControlError(fmt::format("CoordinationSettings: {} lower and {} upper joint limits", s.lower_rad.size(),
                                   s.upper_rad.size()));
  if (!(std::isfinite(s.limit_margin_rad) && s.limit_margin_rad >= 0.0) ||
      !(std::isfinite(s.limit_gain_per_s2) && s.limit_gain_per_s2 >= 0.0))
    throw ControlError(fmt::format("CoordinationSettings: limit_margin_rad = {}, limit_gain_per_s2 = {} (must be finite and >= 0)",
                                   s.limit_margin_rad, s.limit_gain_per_s2));
}

double limitPush(const CoordinationSettings& s, int j, double theta) {
  if (s.limit_gain_per_s2 <= 0.0 || s.limit_margin_rad <= 0.0 || j >= s.lower_rad.size()) return 0.0;
  const double m = s.limit_margin_rad;
  double z = 0.0;
  const double d_lo = theta - s.lower_rad[j], d_hi = s.upper_rad[j] - theta;  // inf for no limit
  if (d_lo < m) z += s.limit_gain_per_s2 * (m - d_lo);
  if (d_hi < m) z -= s.limit_gain_per_s2 * (m - d_hi);
  return z;
}

CoordinationModel::CoordinationModel(const model::Model& robot, const model::PointRef& ee,
                                     const TargetMassProperties& estimate,
                                     const detumble::GraspGeometry& grasp)
    : combined_(combinedModel(robot, ee, estimate, grasp)), ee_(ee), estimate_(estimate), grasp_(grasp) {
  // J_m (6 x nj) must be able to have full row rank for J_m^+ (eq. 33).
  if (robot.nj() < 6)
    throw ControlError(fmt::format(
        "CoordinationModel: model '{}' has {} joints; coordination control needs at least 6",
        robot.name(), robot.nj()));
}

CoordinationData::CoordinationData(const CoordinationModel& m)
    : dyn(m.combined()),
      J(Eigen::MatrixXd::Zero(6, m.nv())),
      J_m_pinv(Eigen::MatrixXd::Zero(m.nj(), 6)),
      A(Eigen::MatrixXd::Zero(m.nv(), kTask)),
      b(Eigen::VectorXd::Zero(m.nv())),
      D_s(Eigen::MatrixXd::Zero(m.nv(), kTask)),
      c_s(Eigen::VectorXd::Zero(m.nv())),
      D_bar(Eigen::MatrixXd::Zero(m.nv() - 3, kReduced)),
      c_bar(Eigen::VectorXd::Zero(m.nv() - 3)),
      N(Eigen::MatrixXd::Zero(m.nj(), m.nj())),
      z(Eigen::VectorXd::Zero(m.nj())),
      psi_s_dot(Eigen::VectorXd::Zero(m.nv())),
      u(Eigen::VectorXd::Zero(m.nv())),
      J_m_work(Eigen::MatrixXd::Zero(6, m.nj())) {}

EndEffectorReference endEffectorReference(const detumble::BezierPath& path,
                                          const detumble::GraspGeometry& grasp, double t_s) {
  // Eq. 25-26: the grasp is rigid and the target's CoM stays at its capture position.
  const Eigen::Matrix3d R_IT = detumble::rotationZyx(path.phi(t_s));
  const Eigen::Vector3d w_T_I = path.wI(t_s);
  const Eigen::Vector3d w_dot_T_I = path.wDotI(t_s);
  const Eigen::Vector3d p_TE_I = R_IT * grasp.p_TE_T_m;
  const detumble::ComReference c = detumble::targetComReference(path, grasp, t_s);
  EndEffectorReference r;
  r.p_E_I_m = c.p_I_m + p_TE_I;
  r.q_IE = Eigen::Quaterniond(R_IT * grasp.R_TE);  // q(phi) (x) q_TE
  r.v_E_I_m_s = c.v_I_m_s + w_T_I.cross(p_TE_I);
  r.w_E_I_rad_s = w_T_I;
  r.a_E_I_m_s2 = c.a_I_m_s2 + w_dot_T_I.cross(p_TE_I) + w_T_I.cross(w_T_I.cross(p_TE_I));
  r.w_dot_E_I_rad_s2 = w_dot_T_I;
  return r;
}

CoordinationResult coordinationControl(const CoordinationModel& cm,
                                       const CoordinationSettings& settings,
                                       const CoordinationReference& reference,
                                       CoordinationData& d, const model::State& state,
                                       double t_s) {
  const model::Model& m = cm.combined();
  checkState(m, state, "coordinationControl");
  checkSettings(settings);
  if (!std::isfinite(t_s))
    throw ControlError(fmt::format("coordinationControl: t_s = {} is not finite", t_s));
  if (d.u.size() != m.nv() || d.J.cols() != m.nv())
    throw ControlError("coordinationControl: data was built for another model");
  const int nj = m.nj(), nv = m.nv();
  CoordinationResult res;
  d.u.setZero();

  // Eq. 12 via the merged model: H and C of robot + estimated target.
  model::computeDynamics(m, d.dyn, state);
  const model::PointRef& ee = cm.endEffector();
  model::pointJacobian(m, d.dyn, ee, d.J);
  const Eigen::Isometry3d X_IE = model::pointPose(m, d.dyn, ee);
  d.psi_s_dot.head<3>() = state.v_B_I;
  d.psi_s_dot.segment<3>(3) = state.w_B_I;
  d.psi_s_dot.tail(nj) = state.theta_dot_rad_s;
  model::Vector6d x_e_dot;
  x_e_dot.noalias() = d.J * d.psi_s_dot;
  // J_dot psi_s_dot (classical acceleration of the point at zero psi_s_ddot). Reruns the
  // kinematics and overwrites dyn.a only; H and C stay.
  const model::Vector6d Jdot_v = model::pointJacobianDotTimesV(m, d.dyn, state, ee);

  // J_m^+ = J_m^T (J_m J_m^T + lambda^2 E)^-1 (eq. 33).
  model::Matrix6d JJt;
  JJt.noalias() = d.J.rightCols(nj) * d.J.rightCols(nj).transpose();
  JJt.diagonal().array() += settings.pinv_damping * settings.pinv_damping;
  const Eigen::LLT<model::Matrix6d> llt(JJt);
  if (llt.info() != Eigen::Success || !(llt.rcond() > kMinRcond)) {
    res.status = ControlStatus::kSingularJacobian;
    return res;
  }
  d.J_m_work = d.J.rightCols(nj);
  llt.solveInPlace(d.J_m_work);  // (J_m J_m^T)^-1 J_m
  d.J_m_pinv = d.J_m_work.transpose();

  // psi_s_ddot = A psi_ddot + b (eq. 33-34).
  d.A.setZero();
  d.A.topLeftCorner<6, 6>().setIdentity();
  d.A.bottomLeftCorner(nj, 6).noalias() = -d.J_m_pinv * d.J.leftCols<6>();
  d.A.bottomRightCorner(nj, 6) = d.J_m_pinv;
  d.b.head<6>().setZero();
  d.b.tail(nj).noalias() = -d.J_m_pinv * Jdot_v;
  if (settings.lower_rad.size() != 0 && settings.lower_rad.size() != nj)
    throw ControlError(fmt::format("coordinationControl: {} joint limits for {} joints", settings.lower_rad.size(), nj));
  const bool limits = settings.limit_gain_per_s2 > 0.0 && settings.lower_rad.size() == nj;
  if (settings.nullspace_damping_per_s > 0.0 || limits) {
    d.N.setIdentity();
    d.N.noalias() -= d.J_m_pinv * d.J.rightCols(nj);
    d.z = -settings.nullspace_damping_per_s * state.theta_dot_rad_s;
    if (limits)
      for (int j = 0; j < nj; ++j) d.z[j] += limitPush(settings, j, state.theta_rad[j]);
    d.b.tail(nj).noalias() += d.N * d.z;
  }
  // D_s psi_ddot + c_s' = u_s (eq. 35-36).
  d.D_s.noalias() = d.dyn.H * d.A;
  d.c_s = d.dyn.C;
  d.c_s.noalias() += d.dyn.H * d.b;

  // Eliminate the base translation (eq. 39-41).
  const Eigen::Matrix3d D11 = d.D_s.topLeftCorner<3, 3>();
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(D11);
  if (!(lu.rcond() > kMinRcond)) {
    res.status = ControlStatus::kSingularInertia;
    return res;
  }
  const Eigen::Matrix<double, 3, kReduced> D11inv_D12 = lu.solve(d.D_s.block<3, kReduced>(0, 3));
  const Eigen::Vector3d D11inv_c1 = lu.solve(d.c_s.head<3>());
  d.D_bar = d.D_s.bottomRightCorner(nv - 3, kReduced);
  d.D_bar.noalias() -= d.D_s.block(3, 0, nv - 3, 3) * D11inv_D12;
  d.c_bar = d.c_s.tail(nv - 3);
  d.c_bar.noalias() -= d.D_s.block(3, 0, nv - 3, 3) * D11inv_c1;

  // Commanded task accelerations (eq. 43-44).
  res.reference = endEffectorReference(reference.path, cm.grasp(), t_s);
  const EndEffectorReference& r = res.reference;
  res.d_eps_B_I = quaternionErrorVector(reference.q_IB_d, state.q_IB);
  res.e_p_E_I_m = r.p_E_I_m - X_IE.translation();
  res.e_v_E_I_m_s = r.v_E_I_m_s - x_e_dot.head<3>();
  res.d_eps_E_I = quaternionErrorVector(r.q_IE, Eigen::Quaterniond(X_IE.linear()));
  res.e_w_E_I_rad_s = r.w_E_I_rad_s - x_e_dot.tail<3>();
  const Gains& gb = settings.base_attitude;
  const Gains& gr = settings.ee_position;
  const Gains& ge = settings.ee_attitude;
  d.y.segment<3>(0) = -gb.kd_per_s * state.w_B_I + gb.kp_per_s2 * res.d_eps_B_I;  // w_B_d = 0
  d.y.segment<3>(3) = r.a_E_I_m_s2 + gr.kd_per_s * res.e_v_E_I_m_s + gr.kp_per_s2 * res.e_p_E_I_m;
  d.y.segment<3>(6) =
      r.w_dot_E_I_rad_s2 + ge.kd_per_s * res.e_w_E_I_rad_s + ge.kp_per_s2 * res.d_eps_E_I;

  // Feedback linearization (eq. 42), no force on the base (eq. 37).
  d.u.tail(nv - 3) = d.c_bar;
  d.u.tail(nv - 3).noalias() += d.D_bar * d.y;
  if (!d.u.allFinite()) {
    d.u.setZero();
    res.status = ControlStatus::kSingularInertia;
    return res;
  }
  res.tau_B_I_Nm = d.u.segment<3>(3);
  return res;
}

}  // namespace grapple::control

#include "grapple/capture/iem_gradient.hpp"

#include <cmath>
#include <limits>

namespace grapple::capture {
namespace {

using model::Vector6d;

// Motion cross product S x V for twists [lin; ang].
inline Vector6d crm(const Vector6d& S, const Vector6d& V) {
  Vector6d r;
  r.head<3>() = S.tail<3>().cross(V.head<3>()) + S.head<3>().cross(V.tail<3>());
  r.tail<3>() = S.tail<3>().cross(V.tail<3>());
  return r;
}

// c + 1/m_t of M_ie = 1 / (c + 1/m_t + 1/m_e) (eq. 14 rearranged).
double targetTerm(const IemTarget& t) {
  const Eigen::Vector3d a = t.r_tp_I_m.cross(t.u_n_I);  // u^T (-[r]x I^-1 [r]x) u = a^T I^-1 a, a = r x u
  return a.dot(t.I_t_I_kgm2.ldlt().solve(a)) + 1.0 / t.mass_kg;
}

}  // namespace

IemWorkspace::IemWorkspace(const model::Model& m)
    : V(static_cast<std::size_t>(m.bodyCount()), Vector6d::Zero()),
      h(static_cast<std::size_t>(m.bodyCount()), Vector6d::Zero()),
      on_path(static_cast<std::size_t>(m.bodyCount()), 0),
      scratch(m.zeroState()) {}

double integratedEffectiveMassAt(const model::Model& m, model::Data& d, const model::State& s,
                                 const model::PointRef& pt, const IemTarget& t) {
  const double m_e = model::effectiveMass(m, d, s, pt, t.u_n_I);
  if (!std::isfinite(m_e)) return std::numeric_limits<double>::quiet_NaN();
  return model::integratedEffectiveMass(m_e, t.mass_kg, t.I_t_I_kgm2, t.r_tp_I_m, t.u_n_I);
}

double iemGradientAnalytic(const model::Model& m, model::Data& d, IemWorkspace& ws,
                           const model::State& s, const model::PointRef& pt, const IemTarget& t,
                           Eigen::Ref<Eigen::VectorXd> grad) {
  model::crba(m, d, s);
  return iemGradientFromDynamics(m, d, ws, pt, t, grad);
}

double iemGradientFromDynamics(const model::Model& m, model::Data& d, IemWorkspace& ws,
                               const model::PointRef& pt, const IemTarget& t,
                               Eigen::Ref<Eigen::VectorXd> grad) {
  d.llt.compute(d.H);
  if (d.llt.info() != Eigen::Success) {
    grad.setZero();
    return std::numeric_limits<double>::quiet_NaN();
  }
  model::pointJacobian(m, d, pt, d.J);
  const Eigen::Vector3d& u = t.u_n_I;
  d.w_nv.noalias() = d.J.topRows<3>().transpose().lazyProduct(u);  // w = J_v^T u
  d.x_nv = d.w_nv;
  d.llt.solveInPlace(d.x_nv);                           // x = H^-1 w
  return iemGradientFromVelocity(m, d, ws, pt, t, grad);
}

double iemGradientFromVelocity(const model::Model& m, model::Data& d, IemWorkspace& ws,
                               const model::PointRef& pt, const IemTarget& t,
                               Eigen::Ref<Eigen::VectorXd> grad) {
  const Eigen::Vector3d& u = t.u_n_I;
  const double sv = d.w_nv.dot(d.x_nv);                 // 1 / m_e (eq. 4)
  const double m_ie = 1.0 / (targetTerm(t) + sv);

  const int nb = m.bodyCount();
  const auto& bodies = m.bodies();
  ws.V[0] = d.x_nv.head<6>();  // base motion subspace is the identity about p_B
  for (int i = 1; i < nb; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    ws.V[k] = ws.V[static_cast<std::size_t>(bodies[k].parent)] + d.S[k] * d.x_nv[5 + i];
  }
  for (int i = 0; i < nb; ++i) ws.h[static_cast<std::size_t>(i)].noalias() = d.M[static_cast<std::size_t>(i)] * ws.V[static_cast<std::size_t>(i)];
  for (int i = nb - 1; i >= 1; --i)
    ws.h[static_cast<std::size_t>(bodies[static_cast<std::size_t>(i)].parent)] += ws.h[static_cast<std::size_t>(i)];
  for (auto& f : ws.on_path) f = 0;
  for (int b = pt.body; b >= 0; b = bodies[static_cast<std::size_t>(b)].parent) ws.on_path[static_cast<std::size_t>(b)] = 1;

  const Eigen::Vector3d r = model::pointPose(m, d, pt).translation() - d.p_I[0];  // from p_B
  const Vector6d& Ve = ws.V[static_cast<std::size_t>(pt.body)];
  const Eigen::Vector3d v_p = Ve.head<3>() + Ve.tail<3>().cross(r);
  for (int i = 1; i < nb; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Vector6d& S = d.S[k];
    const Vector6d& Vl = ws.V[static_cast<std::size_t>(bodies[k].parent)];
    const double dK = -2.0 * ws.h[k].dot(crm(S, Vl));  // x^T dH/dtheta x
    double dW = 0.0;                                    // u^T dJ_v/dtheta x
    if (ws.on_path[k]) {
      const Eigen::Vector3d s_p = S.head<3>() + S.tail<3>().cross(r);
      const Eigen::Vector3d D = v_p - (Vl.head<3>() + Vl.tail<3>().cross(r));
      dW = u.dot(S.tail<3>().cross(D) + Vl.tail<3>().cross(s_p));
    }
    grad[i - 1] = -m_ie * m_ie * (2.0 * dW - dK);
  }
  return m_ie;
}

double iemGradientCentral(const model::Model& m, model::Data& d, IemWorkspace& ws,
                          const model::State& s, const model::PointRef& pt, const IemTarget& t,
                          double h, Eigen::Ref<Eigen::VectorXd> grad) {
  ws.scratch = s;
  for (int j = 0; j < m.nj(); ++j) {
    ws.scratch.theta_rad[j] = s.theta_rad[j] + h;
    const double gp = integratedEffectiveMassAt(m, d, ws.scratch, pt, t);
    ws.scratch.theta_rad[j] = s.theta_rad[j] - h;
    const double gm = integratedEffectiveMassAt(m, d, ws.scratch, pt, t);
    ws.scratch.theta_rad[j] = s.theta_rad[j];
    grad[j] = (gp - gm) / (2.0 * h);
  }
  return integratedEffectiveMassAt(m, d, s, pt, t);
}

}  // namespace grapple::capture

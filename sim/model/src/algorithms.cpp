// Kinematics and dynamics of the floating-base tree, spatial vectors [linear; angular] in I axes
// about the current base point p_B (Featherstone's algorithms in a world-aligned frame, like
// Pinocchio's "world" variants). Treating p_B as a fixed point O that coincides with the base
// point at this instant makes the base columns of every motion subspace the identity.
#include <cmath>
#include <grapple/model/model.hpp>
#include <limits>

namespace grapple::model {
namespace {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

// Motion cross product V x m (V, m twists [lin; ang]).
inline Vector6d crm(const Vector6d& V, const Vector6d& m) {
  Vector6d r;
  const Eigen::Vector3d v = V.head<3>(), w = V.tail<3>();
  r.head<3>() = w.cross(m.head<3>()) + v.cross(m.tail<3>());
  r.tail<3>() = w.cross(m.tail<3>());
  return r;
}

// Force cross product V x* f (f a wrench [force; moment]).
inline Vector6d crf(const Vector6d& V, const Vector6d& f) {
  Vector6d r;
  const Eigen::Vector3d v = V.head<3>(), w = V.tail<3>();
  r.head<3>() = w.cross(f.head<3>());
  r.tail<3>() = w.cross(f.tail<3>()) + v.cross(f.head<3>());
  return r;
}

// Spatial inertia about the reference point: mass m, CoM c from the reference, I_c about the CoM.
inline void spatialInertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& I_c, Matrix6d& M) {
  const Eigen::Matrix3d cx = skew(c);
  M.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  M.topRightCorner<3, 3>() = -m * cx;
  M.bottomLeftCorner<3, 3>() = m * cx;
  M.bottomRightCorner<3, 3>() = I_c - m * cx * cx;
}

// Spatial accelerations with phi_ddot (or zero if null): a_0 = [v_B_dot - w_B x v_B; w_B_dot]
// (derivative of the base twist about a fixed point at p_B), a_i = a_p + S qdd + (V_i x S_i) qd.
void accelerations(const Model& model, Data& d, const State& s, const double* qdd) {
  Vector6d a0 = Vector6d::Zero();
  if (qdd != nullptr) a0 = Eigen::Map<const Vector6d>(qdd);
  a0.head<3>() -= s.w_B_I.cross(s.v_B_I);
  d.a[0] = a0;
  const int nb = model.bodyCount();
  for (int i = 1; i < nb; ++i) {
    const int p = model.bodies()[static_cast<std::size_t>(i)].parent;
    const double qd = s.theta_dot_rad_s[i - 1];
    Vector6d ai = d.a[static_cast<std::size_t>(p)] + crm(d.V[static_cast<std::size_t>(i)], d.S[static_cast<std::size_t>(i)]) * qd;
    if (qdd != nullptr) ai += d.S[static_cast<std::size_t>(i)] * qdd[5 + i];
    d.a[static_cast<std::size_t>(i)] = ai;
  }
}

void bodyInertias(const Model& model, Data& d);
void rneaCore(const Model& model, Data& d, const State& s, const double* qdd, Eigen::VectorXd& out);

// Inverse dynamics into out (nv): f_i = M_i a_i + V_i x* M_i V_i, summed to the root.
void rneaImpl(const Model& model, Data& d, const State& s, const double* qdd, Eigen::VectorXd& out) {
  forwardKinematics(model, d, s);
  bodyInertias(model, d);
  rneaCore(model, d, s, qdd, out);
}

// d.M: body spatial inertias about p_B in I, from forwardKinematics' poses.
void bodyInertias(const Model& model, Data& d) {
  for (int i = 0; i < model.bodyCount(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Inertia& in = model.bodies()[k].inertia;
    const Eigen::Matrix3d I_c_I = d.R_I[k] * in.I_c_kgm2 * d.R_I[k].transpose();
    spatialInertia(in.mass_kg, d.c_I[k] - d.p_I[0], I_c_I, d.M[k]);
  }
}

// H from d.M and d.S (composite-rigid-body algorithm about p_B).
void crbaCore(const Model& model, Data& d) {
  const int nb = model.bodyCount();
  for (int i = 0; i < nb; ++i) d.Ic[static_cast<std::size_t>(i)] = d.M[static_cast<std::size_t>(i)];
  for (int i = nb - 1; i >= 1; --i)
    d.Ic[static_cast<std::size_t>(model.bodies()[static_cast<std::size_t>(i)].parent)] += d.Ic[static_cast<std::size_t>(i)];
  d.H.setZero();
  d.H.topLeftCorner<6, 6>() = d.Ic[0];
  for (int i = 1; i < nb; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Vector6d F = d.Ic[k] * d.S[k];
    const int col = 5 + i;
    d.H(col, col) = d.S[k].dot(F);
    for (int j = model.bodies()[k].parent; j > 0; j = model.bodies()[static_cast<std::size_t>(j)].parent) {
      const double hij = d.S[static_cast<std::size_t>(j)].dot(F);
      d.H(5 + j, col) = hij;
      d.H(col, 5 + j) = hij;
    }
    d.H.block<6, 1>(0, col) = F;
    d.H.block<1, 6>(col, 0) = F.transpose();
  }
}

// Inverse dynamics from d.M, d.S, d.V (forwardKinematics + bodyInertias done).
void rneaCore(const Model& model, Data& d, const State& s, const double* qdd, Eigen::VectorXd& out) {
  accelerations(model, d, s, qdd);
  const int nb = model.bodyCount();
  for (int i = 0; i < nb; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Vector6d h = d.M[k] * d.V[k];
    d.f[k] = d.M[k] * d.a[k] + crf(d.V[k], h);
  }
  for (int i = nb - 1; i >= 1; --i) {
    const std::size_t k = static_cast<std::size_t>(i);
    out[5 + i] = d.S[k].dot(d.f[k]);
    d.f[static_cast<std::size_t>(model.bodies()[k].parent)] += d.f[k];
  }
  out.head<6>() = d.f[0];
}

inline Eigen::Vector3d pointInI(const Data& d, const PointRef& pt) {
  const std::size_t b = static_cast<std::size_t>(pt.body);
  return d.p_I[b] + d.R_I[b] * pt.p_body_m;
}

}  // namespace

Data::Data(const Model& model) {
  const std::size_t nb = static_cast<std::size_t>(model.bodyCount());
  const int nv = model.nv(), nj = model.nj();
  R_I.assign(nb, Eigen::Matrix3d::Identity());
  p_I.assign(nb, Eigen::Vector3d::Zero());
  c_I.assign(nb, Eigen::Vector3d::Zero());
  V.assign(nb, Vector6d::Zero());
  S.assign(nb, Vector6d::Zero());
  M.assign(nb, Matrix6d::Zero());
  Ic.assign(nb, Matrix6d::Zero());
  a.assign(nb, Vector6d::Zero());
  f.assign(nb, Vector6d::Zero());
  H = Eigen::MatrixXd::Zero(nv, nv);
  C = Eigen::VectorXd::Zero(nv);
  tau = Eigen::VectorXd::Zero(nv);
  phi_ddot = Eigen::VectorXd::Zero(nv);
  llt = Eigen::LLT<Eigen::MatrixXd>(nv);
  llt.compute(Eigen::MatrixXd::Identity(nv, nv));  // sizes the internal storage once
  J = Eigen::MatrixXd::Zero(6, nv);
  X = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, nj);
  w_nv = Eigen::VectorXd::Zero(nv);
  x_nv = Eigen::VectorXd::Zero(nv);
  dtheta = Eigen::VectorXd::Zero(nj);
}

void forwardKinematics(const Model& model, Data& d, const State& s) {
  const int nb = model.bodyCount();
  if (s.theta_rad.size() != model.nj() || s.theta_dot_rad_s.size() != model.nj() ||
      static_cast<int>(d.R_I.size()) != nb)
    throw ModelError("forwardKinematics: state or data sizes do not match model '" + model.name() + "'");
  d.R_I[0] = s.q_IB.normalized().toRotationMatrix();
  d.p_I[0] = s.p_B_I;
  d.V[0].head<3>() = s.v_B_I;
  d.V[0].tail<3>() = s.w_B_I;
  for (int i = 1; i < nb; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Body& b = model.bodies()[k];
    const std::size_t p = static_cast<std::size_t>(b.parent);
    const Eigen::Matrix3d R_IJ = d.R_I[p] * b.R_PJ;  // joint frame at theta 0
    d.R_I[k] = R_IJ * Eigen::AngleAxisd(s.theta_rad[i - 1], b.axis_B).toRotationMatrix();
    d.p_I[k] = d.p_I[p] + d.R_I[p] * b.p_PJ_P;
    const Eigen::Vector3d z = R_IJ * b.axis_B;  // the axis is invariant under its own rotation
    const Eigen::Vector3d r = d.p_I[k] - s.p_B_I;
    d.S[k].head<3>() = r.cross(z);
    d.S[k].tail<3>() = z;
    d.V[k] = d.V[p] + d.S[k] * s.theta_dot_rad_s[i - 1];
  }
  for (int i = 0; i < nb; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    d.c_I[k] = d.p_I[k] + d.R_I[k] * model.bodies()[k].inertia.c_m;
  }
}

Eigen::Isometry3d pointPose(const Model&, const Data& d, const PointRef& pt) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = d.R_I[static_cast<std::size_t>(pt.body)] * pt.R_BF;
  X.translation() = pointInI(d, pt);
  return X;
}

Vector6d pointVelocity(const Model&, const Data& d, const PointRef& pt) {
  const Vector6d& V = d.V[static_cast<std::size_t>(pt.body)];
  const Eigen::Vector3d r = pointInI(d, pt) - d.p_I[0];
  Vector6d out;
  out.head<3>() = V.head<3>() + V.tail<3>().cross(r);
  out.tail<3>() = V.tail<3>();
  return out;
}

void pointJacobian(const Model& model, const Data& d, const PointRef& pt, Eigen::Ref<Eigen::MatrixXd> J) {
  const Eigen::Vector3d r = pointInI(d, pt) - d.p_I[0];
  J.setZero();
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(0, 3) = -skew(r);
  J.block<3, 3>(3, 3).setIdentity();
  for (int i = pt.body; i > 0; i = model.bodies()[static_cast<std::size_t>(i)].parent) {
    const Vector6d& S = d.S[static_cast<std::size_t>(i)];
    J.block<3, 1>(0, 5 + i) = S.head<3>() + S.tail<3>().cross(r);
    J.block<3, 1>(3, 5 + i) = S.tail<3>();
  }
}

Vector6d pointJacobianDotTimesV(const Model& model, Data& d, const State& s, const PointRef& pt) {
  forwardKinematics(model, d, s);
  accelerations(model, d, s, nullptr);
  const std::size_t b = static_cast<std::size_t>(pt.body);
  const Eigen::Vector3d r = pointInI(d, pt) - s.p_B_I;
  const Vector6d& V = d.V[b];
  const Vector6d& A = d.a[b];
  const Eigen::Vector3d v_p = V.head<3>() + V.tail<3>().cross(r);
  Vector6d out;
  out.head<3>() = A.head<3>() + A.tail<3>().cross(r) + V.tail<3>().cross(v_p);  // classical
  out.tail<3>() = A.tail<3>();
  return out;
}

void crba(const Model& model, Data& d, const State& s) {
  forwardKinematics(model, d, s);
  bodyInertias(model, d);
  crbaCore(model, d);
}

void computeDynamics(const Model& model, Data& d, const State& s) {
  forwardKinematics(model, d, s);
  bodyInertias(model, d);
  crbaCore(model, d);
  rneaCore(model, d, s, nullptr, d.C);
}

void nonlinearEffects(const Model& model, Data& d, const State& s) { rneaImpl(model, d, s, nullptr, d.C); }

const Eigen::VectorXd& rnea(const Model& model, Data& d, const State& s,
                            const Eigen::Ref<const Eigen::VectorXd>& phi_ddot) {
  if (phi_ddot.size() != model.nv())
    throw ModelError("rnea: phi_ddot has the wrong size");
  rneaImpl(model, d, s, phi_ddot.data(), d.tau);
  return d.tau;
}

bool forwardDynamics(const Model& model, Data& d, const State& s,
                     const Eigen::Ref<const Eigen::VectorXd>& tau) {
  if (tau.size() != model.nv()) throw ModelError("forwardDynamics: tau has the wrong size");
  computeDynamics(model, d, s);
  d.llt.compute(d.H);
  if (d.llt.info() != Eigen::Success) return false;
  d.phi_ddot = tau - d.C;
  d.llt.solveInPlace(d.phi_ddot);
  return true;
}

Eigen::Vector3d centerOfMass(const Model& model, Data& d, const State& s) {
  forwardKinematics(model, d, s);
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();
  for (int i = 0; i < model.bodyCount(); ++i)
    mc += model.bodies()[static_cast<std::size_t>(i)].inertia.mass_kg * d.c_I[static_cast<std::size_t>(i)];
  d.com_I = mc / model.totalMass_kg();
  return d.com_I;
}

Momentum momentum(const Model& model, Data& d, const State& s) {
  const Eigen::Vector3d com = centerOfMass(model, d, s);
  Momentum h;
  for (int i = 0; i < model.bodyCount(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Inertia& in = model.bodies()[k].inertia;
    const Eigen::Vector3d w = d.V[k].tail<3>();
    const Eigen::Vector3d v_c = d.V[k].head<3>() + w.cross(d.c_I[k] - s.p_B_I);
    const Eigen::Matrix3d I_c_I = d.R_I[k] * in.I_c_kgm2 * d.R_I[k].transpose();
    h.P_I += in.mass_kg * v_c;
    h.L_I += I_c_I * w + (d.c_I[k] - com).cross(in.mass_kg * v_c);
  }
  return h;
}

void generalizedJacobian(const Model& model, Data& d, const State& s, const PointRef& pt,
                         Eigen::Ref<Eigen::MatrixXd> J_f, Eigen::Ref<Vector6d> drift) {
  crba(model, d, s);
  generalizedJacobianFromDynamics(model, d, s, pt, J_f, drift);
}

namespace {
// data.X = H_b^-1 H_bm, column by column.
void baseCoupling(const Model& model, Data& d, const BaseInertiaSolver& hb_solver) {
  for (int j = 0; j < model.nj(); ++j) d.X.col(j) = hb_solver.solve(d.H.block<6, 1>(0, 6 + j));
}
}  // namespace

void generalizedJacobianFromDynamics(const Model& model, Data& d, const State& s, const PointRef& pt,
                                     Eigen::Ref<Eigen::MatrixXd> J_f, Eigen::Ref<Vector6d> drift) {
  const int nj = model.nj();
  pointJacobian(model, d, pt, d.J);
  // x_b_dot = H_b^-1 (h_b - H_bm theta_dot) (momentum conservation); eq. 29 for h_b = 0.
  baseCoupling(model, d, BaseInertiaSolver(d.H.topLeftCorner<6, 6>()));
  J_f.noalias() = d.J.rightCols(nj);
  J_f.noalias() -= d.J.leftCols<6>() * d.X;
  // H_b^-1 h_b = v_b + H_b^-1 H_bm theta_dot
  Vector6d vb;
  vb.head<3>() = s.v_B_I;
  vb.tail<3>() = s.w_B_I;
  vb.noalias() += d.X * s.theta_dot_rad_s;
  drift.noalias() = d.J.leftCols<6>() * vb;
}

Vector6d momentumAboutBase(const Model& model, const Data& d, const State& s, const Momentum& h) {
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();
  for (int i = 0; i < model.bodyCount(); ++i)
    mc += model.bodies()[static_cast<std::size_t>(i)].inertia.mass_kg * d.c_I[static_cast<std::size_t>(i)];
  Vector6d hb;  // [P; L_c + (com - p_B) x P]
  hb.head<3>() = h.P_I;
  hb.tail<3>() = h.L_I + (mc / model.totalMass_kg() - s.p_B_I).cross(h.P_I);
  return hb;
}

void generalizedJacobianFromMomentum(const Model& model, Data& d, const State& s, const PointRef& pt, const Momentum& h,
                                     BaseMotion motion, const BaseInertiaSolver& hb_solver,
                                     Eigen::Matrix<double, 6, Eigen::Dynamic>& Xm, Vector6d& b0, Eigen::MatrixXd& J_f,
                                     Vector6d& drift) {
  const int nj = model.nj();
  pointJacobian(model, d, pt, d.J);
  // Small products are written lazy: Eigen's blocked GEMM costs more than it saves at n <= 7.
  baseCoupling(model, d, hb_solver);
  if (motion == BaseMotion::kAttitudeHeld) {
    const double mtot = model.totalMass_kg();
    Xm.setZero();
    Xm.topRows<3>() = d.H.block(0, 6, 3, nj) / mtot;
    b0.head<3>() = h.P_I / mtot;
    b0.tail<3>().setZero();
  } else {
    Xm = d.X;
    b0 = hb_solver.solve(momentumAboutBase(model, d, s, h));  // base twist at theta_dot = 0
  }
  J_f.noalias() = d.J.rightCols(nj);
  J_f.noalias() -= d.J.leftCols<6>().lazyProduct(Xm);  // eq. 29
  drift.noalias() = d.J.leftCols<6>() * b0;
}

Vector6d baseTwistFromMomentumFromDynamics(const Model& model, const Data& d, const State& s, const Momentum& h,
                                           BaseMotion motion, const Eigen::VectorXd& qd) {
  if (motion == BaseMotion::kAttitudeHeld) {
    Vector6d tw = Vector6d::Zero();
    tw.head<3>() = (h.P_I - d.H.block(0, 6, 3, model.nj()).lazyProduct(qd)) / model.totalMass_kg();
    return tw;
  }
  const BaseInertiaSolver hb_solver(d.H.topLeftCorner<6, 6>());
  Vector6d y = momentumAboutBase(model, d, s, h);
  y.noalias() -= d.H.topRightCorner(6, model.nj()).lazyProduct(qd);
  return hb_solver.solve(y);
}

Vector6d baseTwistFromMomentum(const Model& model, Data& d, const State& s, const Momentum& h) {
  crba(model, d, s);
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();
  for (int i = 0; i < model.bodyCount(); ++i)
    mc += model.bodies()[static_cast<std::size_t>(i)].inertia.mass_kg * d.c_I[static_cast<std::size_t>(i)];
  d.com_I = mc / model.totalMass_kg();
  return baseTwistFromMomentumFromDynamics(model, d, s, h, BaseMotion::kFree, s.theta_dot_rad_s);
}

double effectiveMass(const Model& model, Data& d, const State& s, const PointRef& pt,
                     const Eigen::Vector3d& u_I) {
  crba(model, d, s);
  return effectiveMassFromDynamics(model, d, pt, u_I);
}

double effectiveMassFromDynamics(const Model& model, Data& d, const PointRef& pt, const Eigen::Vector3d& u_I) {
  d.llt.compute(d.H);
  if (d.llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  pointJacobian(model, d, pt, d.J);
  d.w_nv.noalias() = d.J.topRows<3>().transpose() * u_I;  // J_v^T u
  d.x_nv = d.w_nv;
  d.llt.solveInPlace(d.x_nv);
  return 1.0 / d.w_nv.dot(d.x_nv);  // eq. 4
}

double integratedEffectiveMass(double m_e, double m_t, const Eigen::Matrix3d& I_t_I,
                               const Eigen::Vector3d& r_tp_I, const Eigen::Vector3d& u_n_I) {
  const Eigen::Matrix3d rx = skew(r_tp_I);
  const Eigen::Matrix3d A =
      -rx * I_t_I.inverse() * rx + ((m_e + m_t) / (m_t * m_e)) * Eigen::Matrix3d::Identity();
  return 1.0 / u_n_I.dot(A * u_n_I);  // eq. 14
}

}  // namespace grapple::model

// Capture quantities: effective mass and IEM (eq. 4, 14) against a direct impulse computation and
// the paper's Table 3; the generalized Jacobian (eq. 29) against the base motion momentum
// conservation implies.
#include <gtest/gtest.h>

#include "test_models.hpp"

namespace grapple::model {
namespace {

using test::randomState;
using test::robotPath;

double zhangIem(const Model& m, Data& d, const Eigen::Vector3d& deg) {
  State s = m.zeroState();  // base at its initial pose
  s.theta_rad = deg * M_PI / 180.0;
  const Eigen::Vector3d u_n(1, 0, 0);  // target x axis, target at zero attitude
  const double m_e = effectiveMass(m, d, s, m.point("ee"), u_n);
  return integratedEffectiveMass(m_e, 200.0, 100.0 * Eigen::Matrix3d::Identity(), {-0.25, 0.15, 0.0}, u_n);
}

TEST(Capture, Zhang3DofIemMatchesPaperTable3) {
  const Model m = loadUrdf(robotPath("zhang3dof.urdf"));
  Data d(m);
  // Paper Table 3 rows (capture.md §5); tolerance 0.3 % (the links are the solid cylinders the
  // paper computed with, its Table 2 prints them rounded; the table itself has 4 digits).
  const double a = zhangIem(m, d, {36, 30, -4}), b = zhangIem(m, d, {0, 90, -90}), c = zhangIem(m, d, {46, -45, 0});
  std::printf("Zhang M_ie: [36,30,-4] %.4f kg (paper 1.555), [0,90,-90] %.4f (5.817), [46,-45,0] %.4f (13.74)\n", a, b, c);
  EXPECT_NEAR(a, 1.555, 0.003 * 1.555);
  EXPECT_NEAR(b, 5.817, 0.003 * 5.817);
  EXPECT_NEAR(c, 13.74, 0.003 * 13.74);
}

// Impulse P = M_ie (1 + c_r) v_rel_n u_n on the robot at the contact point (dphi_dot = H^-1 J_v^T P)
// and -P on the free rigid target at r_tp: the normal relative velocity must reverse with c_r.
void checkRestitution(const Model& m, std::uint32_t seed) {
  Data d(m);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const PointRef ee = m.point("ee");
  for (int trial = 0; trial < 20; ++trial) {
    const State s = randomState(m, rng);
    const Eigen::Vector3d u_n = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const double m_t = 50.0 + 100.0 * (u(rng) + 1.0);
    const Eigen::Matrix3d R_t = test::randomRotation(rng);
    const Eigen::Matrix3d I_t = R_t * Eigen::Vector3d(10 + 5 * u(rng), 15 + 5 * u(rng), 12 + 5 * u(rng)).asDiagonal() * R_t.transpose();
    const Eigen::Vector3d r_tp(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
    const Eigen::Vector3d v_t(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)), w_t(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
    const double c_r = 0.5 + 0.4 * (u(rng) + 1.0) / 2.0;

    const double m_e = effectiveMass(m, d, s, ee, u_n);
    const double M_ie = integratedEffectiveMass(m_e, m_t, I_t, r_tp, u_n);
    forwardKinematics(m, d, s);
    const Eigen::Vector3d v_e = pointVelocity(m, d, ee).head<3>();
    const Eigen::Vector3d v_tp = v_t + w_t.cross(r_tp);
    const double vrel_before = u_n.dot(v_e - v_tp);
    const Eigen::Vector3d P = -M_ie * (1 + c_r) * vrel_before * u_n;  // on the robot

    // robot: dphi_dot = H^-1 J_v^T P, by a dense solve of our own
    crba(m, d, s);
    const Eigen::MatrixXd H = d.H;
    Eigen::MatrixXd J(6, m.nv());
    pointJacobian(m, d, ee, J);
    const Eigen::VectorXd dphi = H.fullPivLu().solve(J.topRows<3>().transpose() * P);
    const Eigen::Vector3d v_e_after = v_e + J.topRows<3>() * dphi;
    // target: rigid body, -P at r_tp
    const Eigen::Vector3d v_t_after = v_t - P / m_t;
    const Eigen::Vector3d w_t_after = w_t + I_t.inverse() * r_tp.cross(-P);
    const double vrel_after = u_n.dot(v_e_after - (v_t_after + w_t_after.cross(r_tp)));
    EXPECT_NEAR(vrel_after, -c_r * vrel_before, 1e-10 * (1 + std::abs(vrel_before)));
    // m_e alone: the robot's point response along u_n to a unit impulse is 1/m_e
    const Eigen::VectorXd dphi_unit = H.ldlt().solve(J.topRows<3>().transpose() * u_n);
    EXPECT_NEAR(u_n.dot(J.topRows<3>() * dphi_unit), 1.0 / m_e, 1e-10 / m_e);
  }
}

TEST(Capture, ImpulseAtIemSatisfiesRestitutionZhang) { checkRestitution(loadUrdf(robotPath("zhang3dof.urdf")), 31); }
TEST(Capture, ImpulseAtIemSatisfiesRestitutionWang) { checkRestitution(loadUrdf(robotPath("wang7dof.urdf")), 32); }
TEST(Capture, ImpulseAtIemSatisfiesRestitutionBranched) { checkRestitution(test::branchedModel(), 33); }

TEST(Capture, IemLimits) {
  // A massive target with the contact on its CoM line: M_ie -> m_e m_t / (m_e + m_t).
  const Eigen::Vector3d u(0, 0, 1);
  EXPECT_NEAR(integratedEffectiveMass(2.0, 6.0, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), u), 1.5, 1e-14);
  // Off-centre contact lowers it: 1/M = 1/m_e + 1/m_t + |r x u|^2 / I
  EXPECT_NEAR(integratedEffectiveMass(2.0, 6.0, 4.0 * Eigen::Matrix3d::Identity(), {1, 0, 0}, u),
              1.0 / (0.5 + 1.0 / 6.0 + 0.25), 1e-14);
}

// Kinematic integration (RK4) of the state with theta_dot(t) prescribed and the base twist from
// momentum conservation, alongside x_e integrated from J_f theta_dot + drift.
void checkGeneralizedJacobian(const Model& m, const Momentum& h, std::uint32_t seed) {
  Data d(m);
  std::mt19937 rng(seed);
  State s = randomState(m, rng);
  const Eigen::VectorXd th0 = s.theta_rad;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd a(m.nj()), w(m.nj());
  for (int k = 0; k < m.nj(); ++k) { a[k] = 0.4 * u(rng); w[k] = 1.0 + u(rng); }
  auto thetaDot = [&](double t) { return Eigen::VectorXd((a.array() * (w.array() * t).cos()).matrix()); };
  const PointRef ee = m.point("ee");
  Eigen::MatrixXd Jf(6, m.nj());
  Vector6d drift;
  // y = [p, q(4), theta, x_e(3)]
  auto deriv = [&](double t, const Eigen::VectorXd& y, Eigen::VectorXd& dy) {
    State st = m.zeroState();
    st.p_B_I = y.head<3>();
    st.q_IB = Eigen::Quaterniond(y[3], y[4], y[5], y[6]).normalized();
    st.theta_rad = y.segment(7, m.nj());
    st.theta_dot_rad_s = thetaDot(t);
    const Vector6d vb = baseTwistFromMomentum(m, d, st, h);
    st.v_B_I = vb.head<3>();
    st.w_B_I = vb.tail<3>();
    generalizedJacobian(m, d, st, ee, Jf, drift);
    dy.resize(y.size());
    dy.head<3>() = st.v_B_I;
    const Eigen::Quaterniond qd = Eigen::Quaterniond(0, st.w_B_I.x(), st.w_B_I.y(), st.w_B_I.z()) * st.q_IB;
    dy.segment<4>(3) << 0.5 * qd.w(), 0.5 * qd.x(), 0.5 * qd.y(), 0.5 * qd.z();
    dy.segment(7, m.nj()) = st.theta_dot_rad_s;
    dy.tail<3>() = (Jf * st.theta_dot_rad_s + drift).head<3>();
  };
  forwardKinematics(m, d, s);
  Eigen::VectorXd y(7 + m.nj() + 3);
  y << s.p_B_I, s.q_IB.w(), s.q_IB.x(), s.q_IB.y(), s.q_IB.z(), s.theta_rad, pointPose(m, d, ee).translation();
  const Eigen::Vector3d ee0 = y.tail<3>();
  const double dt = 2e-3;
  Eigen::VectorXd k1, k2, k3, k4;
  double t = 0.0;
  for (int i = 0; i < 1000; ++i, t += dt) {
    deriv(t, y, k1);
    deriv(t + dt / 2, y + dt / 2 * k1, k2);
    deriv(t + dt / 2, y + dt / 2 * k2, k3);
    deriv(t + dt, y + dt * k3, k4);
    y += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  State s1 = m.zeroState();
  s1.p_B_I = y.head<3>();
  s1.q_IB = Eigen::Quaterniond(y[3], y[4], y[5], y[6]).normalized();
  s1.theta_rad = y.segment(7, m.nj());
  s1.theta_dot_rad_s = thetaDot(t);
  const Vector6d vb = baseTwistFromMomentum(m, d, s1, h);
  s1.v_B_I = vb.head<3>();
  s1.w_B_I = vb.tail<3>();
  forwardKinematics(m, d, s1);
  const Eigen::Vector3d ee_fk = pointPose(m, d, ee).translation();
  const Eigen::Vector3d ee_int = y.tail<3>();
  EXPECT_GT((ee_int - ee0).norm(), 0.05);  // the end-effector really moved
  EXPECT_GT((s1.theta_rad - th0).norm(), 0.05);
  EXPECT_NEAR((ee_fk - ee_int).norm(), 0.0, 1e-9);
  // the state built from baseTwistFromMomentum carries that momentum (momentum() sums bodies)
  const Momentum h1 = momentum(m, d, s1);
  EXPECT_NEAR((h1.P_I - h.P_I).norm(), 0.0, 1e-10);
  EXPECT_NEAR((h1.L_I - h.L_I).norm(), 0.0, 1e-10);
}

TEST(Capture, GeneralizedJacobianZeroMomentum) {
  checkGeneralizedJacobian(loadUrdf(robotPath("wang7dof.urdf")), Momentum{}, 41);
  checkGeneralizedJacobian(loadUrdf(robotPath("zhang3dof.urdf")), Momentum{}, 42);
  checkGeneralizedJacobian(test::branchedModel(), Momentum{}, 43);
}

TEST(Capture, GeneralizedJacobianDriftWithMomentum) {
  Momentum h;
  h.P_I = Eigen::Vector3d(3.0, -2.0, 1.0);
  h.L_I = Eigen::Vector3d(-1.0, 4.0, 2.5);
  checkGeneralizedJacobian(loadUrdf(robotPath("wang7dof.urdf")), h, 44);
  checkGeneralizedJacobian(test::branchedModel(), h, 45);
}

TEST(Capture, DriftIsTheEndEffectorVelocityOfTheMomentumAlone) {
  const Model m = loadUrdf(robotPath("wang7dof.urdf"));
  Data d(m);
  std::mt19937 rng(46);
  const PointRef ee = m.point("ee");
  Eigen::MatrixXd Jf(6, m.nj());
  Vector6d drift, drift0;
  for (int trial = 0; trial < 10; ++trial) {
    State s = randomState(m, rng);
    const Momentum h = momentum(m, d, s);
    generalizedJacobian(m, d, s, ee, Jf, drift);
    // the same momentum with the joints at rest: the EE moves with the drift only
    State r = s;
    r.theta_dot_rad_s.setZero();
    const Vector6d vb = baseTwistFromMomentum(m, d, r, h);
    r.v_B_I = vb.head<3>();
    r.w_B_I = vb.tail<3>();
    forwardKinematics(m, d, r);
    EXPECT_NEAR((pointVelocity(m, d, ee) - drift).norm(), 0.0, 1e-10 * (1 + drift.norm()));
    EXPECT_GT(drift.norm(), 1e-3);
    // zero momentum: zero drift
    State z = s;
    const Vector6d vz = baseTwistFromMomentum(m, d, z, Momentum{});
    z.v_B_I = vz.head<3>();
    z.w_B_I = vz.tail<3>();
    generalizedJacobian(m, d, z, ee, Jf, drift0);
    EXPECT_LT(drift0.norm(), 1e-12);
  }
}

TEST(Capture, SharedPassVariantsEqualTheStandaloneOnes) {
  const Model m = loadUrdf(robotPath("wang7dof.urdf"));
  Data d(m);
  std::mt19937 rng(47);
  const PointRef ee = m.point("ee");
  Eigen::MatrixXd Jf1(6, m.nj()), Jf2(6, m.nj());
  Vector6d dr1, dr2;
  const Eigen::Vector3d u = Eigen::Vector3d(0.2, -0.5, 0.8).normalized();
  for (int trial = 0; trial < 5; ++trial) {
    const State s = randomState(m, rng);
    crba(m, d, s);
    const Eigen::MatrixXd H = d.H;
    nonlinearEffects(m, d, s);
    const Eigen::VectorXd C = d.C;
    generalizedJacobian(m, d, s, ee, Jf1, dr1);
    const double me1 = effectiveMass(m, d, s, ee, u);
    computeDynamics(m, d, s);
    EXPECT_EQ((d.H - H).norm(), 0.0);
    EXPECT_NEAR((d.C - C).norm(), 0.0, 1e-14 * (1 + C.norm()));
    generalizedJacobianFromDynamics(m, d, s, ee, Jf2, dr2);
    const double me2 = effectiveMassFromDynamics(m, d, ee, u);
    EXPECT_EQ((Jf1 - Jf2).norm(), 0.0);
    EXPECT_EQ((dr1 - dr2).norm(), 0.0);
    EXPECT_EQ(me1, me2);
  }
}

}  // namespace
}  // namespace grapple::model

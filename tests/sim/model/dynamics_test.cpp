// H, C and the dynamics algorithms checked against each other and against physics:
// RNEA vs CRBA, kinetic energy from body sums, momentum rows of H, and conservation of momentum
// and the energy balance in a free-floating RK4 integration driven by joint torques.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "test_models.hpp"

namespace grapple::model {
namespace {

using test::randomState;
using test::robotPath;

Model loadNamed(const std::string& n) { return n == "branched" ? test::branchedModel() : loadUrdf(robotPath(n)); }

Eigen::VectorXd phiDot(const State& s) {
  Eigen::VectorXd v(6 + s.theta_rad.size());
  v << s.v_B_I, s.w_B_I, s.theta_dot_rad_s;
  return v;
}

class DynamicsOnModels : public ::testing::TestWithParam<std::string> {};

TEST_P(DynamicsOnModels, MassMatrixIsSymmetricPositiveDefiniteAndGivesKineticEnergy) {
  const Model m = loadNamed(GetParam());
  Data d(m);
  std::mt19937 rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    const State s = randomState(m, rng);
    crba(m, d, s);
    EXPECT_NEAR((d.H - d.H.transpose()).norm(), 0.0, 1e-12);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(d.H).eigenvalues().minCoeff(), 0.0);
    // kinetic energy body by body from CoM velocities finite-differenced along the motion
    double T = 0.0;
    for (int i = 0; i < m.bodyCount(); ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const Inertia& in = m.body(i).inertia;
      const Eigen::Vector3d w = d.V[k].tail<3>();
      const Eigen::Vector3d vc = d.V[k].head<3>() + w.cross(d.c_I[k] - s.p_B_I);
      T += 0.5 * in.mass_kg * vc.squaredNorm() + 0.5 * w.dot(d.R_I[k] * in.I_c_kgm2 * d.R_I[k].transpose() * w);
    }
    const Eigen::VectorXd v = phiDot(s);
    EXPECT_NEAR(0.5 * v.dot(d.H * v), T, 1e-10 * (1.0 + T));
  }
}

TEST_P(DynamicsOnModels, RneaEqualsCrbaPlusNonlinearEffects) {
  const Model m = loadNamed(GetParam());
  Data d(m);
  std::mt19937 rng(22);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const State s = randomState(m, rng, 1.0);
    Eigen::VectorXd qdd(m.nv());
    for (int k = 0; k < m.nv(); ++k) qdd[k] = n(rng);
    crba(m, d, s);
    const Eigen::MatrixXd H = d.H;
    nonlinearEffects(m, d, s);
    const Eigen::VectorXd C = d.C;
    const Eigen::VectorXd tau = rnea(m, d, s, qdd);
    EXPECT_NEAR((tau - (H * qdd + C)).norm(), 0.0, 1e-9 * (1.0 + tau.norm()));
    // forward dynamics inverts it
    ASSERT_TRUE(forwardDynamics(m, d, s, tau));
    EXPECT_NEAR((d.phi_ddot - qdd).norm(), 0.0, 1e-8 * (1.0 + qdd.norm()));
  }
}

TEST_P(DynamicsOnModels, BaseRowsOfHPhiDotAreTheMomentum) {
  const Model m = loadNamed(GetParam());
  Data d(m);
  std::mt19937 rng(23);
  for (int trial = 0; trial < 20; ++trial) {
    const State s = randomState(m, rng);
    const Momentum h = momentum(m, d, s);
    const Eigen::Vector3d com = d.com_I;
    crba(m, d, s);
    const Eigen::VectorXd hb = d.H.topRows(6) * phiDot(s);
    EXPECT_NEAR((hb.head<3>() - h.P_I).norm(), 0.0, 1e-10 * (1 + h.P_I.norm()));
    EXPECT_NEAR((hb.tail<3>() - (h.L_I + (com - s.p_B_I).cross(h.P_I))).norm(), 0.0, 1e-10 * (1 + h.L_I.norm()));
    // and the base twist recovered from that momentum is the state's
    const Vector6d vb = baseTwistFromMomentum(m, d, s, h);
    EXPECT_NEAR((vb.head<3>() - s.v_B_I).norm(), 0.0, 1e-10);
    EXPECT_NEAR((vb.tail<3>() - s.w_B_I).norm(), 0.0, 1e-10);
  }
}

// RK4 on (p, q, theta, v, w, theta_dot) with phi_ddot from forwardDynamics.
struct Deriv {
  Eigen::VectorXd x;  // [p(3) q(4: w x y z) theta(nj) phidot(nv)]
};
Eigen::VectorXd pack(const State& s) {
  const int nj = static_cast<int>(s.theta_rad.size());
  Eigen::VectorXd x(7 + nj + 6 + nj);
  x << s.p_B_I, s.q_IB.w(), s.q_IB.x(), s.q_IB.y(), s.q_IB.z(), s.theta_rad, s.v_B_I, s.w_B_I, s.theta_dot_rad_s;
  return x;
}
State unpack(const Eigen::VectorXd& x, int nj) {
  State s;
  s.p_B_I = x.head<3>();
  s.q_IB = Eigen::Quaterniond(x[3], x[4], x[5], x[6]).normalized();
  s.theta_rad = x.segment(7, nj);
  s.v_B_I = x.segment<3>(7 + nj);
  s.w_B_I = x.segment<3>(10 + nj);
  s.theta_dot_rad_s = x.segment(13 + nj, nj);
  return s;
}
Eigen::VectorXd rate(const Model& m, Data& d, const Eigen::VectorXd& x, const Eigen::VectorXd& tau) {
  const int nj = m.nj();
  const State s = unpack(x, nj);
  EXPECT_TRUE(forwardDynamics(m, d, s, tau));
  Eigen::VectorXd r(x.size());
  r.head<3>() = s.v_B_I;
  const Eigen::Quaterniond qd = Eigen::Quaterniond(0, s.w_B_I.x(), s.w_B_I.y(), s.w_B_I.z()) * s.q_IB;
  r.segment<4>(3) << 0.5 * qd.w(), 0.5 * qd.x(), 0.5 * qd.y(), 0.5 * qd.z();
  r.segment(7, nj) = s.theta_dot_rad_s;
  r.tail(m.nv()) = d.phi_ddot;
  return r;
}

TEST_P(DynamicsOnModels, FreeFloatingMotionConservesMomentumAndBalancesEnergy) {
  const Model m = loadNamed(GetParam());
  Data d(m);
  std::mt19937 rng(24);
  State s0 = randomState(m, rng, 0.5);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nv());
  for (int k = 0; k < m.nj(); ++k) tau[6 + k] = 0.2 * n(rng);  // internal torques only
  const Momentum h0 = momentum(m, d, s0);
  crba(m, d, s0);
  const double T0 = 0.5 * phiDot(s0).dot(d.H * phiDot(s0));
  Eigen::VectorXd x = pack(s0);
  const double dt = 1e-3;
  double work = 0.0;  // integral of theta_dot . tau (RK4 alongside)
  for (int step = 0; step < 1000; ++step) {
    auto power = [&](const Eigen::VectorXd& xx) { return xx.tail(m.nj()).dot(tau.tail(m.nj())); };
    const Eigen::VectorXd k1 = rate(m, d, x, tau);
    const Eigen::VectorXd x2 = x + 0.5 * dt * k1;
    const Eigen::VectorXd k2 = rate(m, d, x2, tau);
    const Eigen::VectorXd x3 = x + 0.5 * dt * k2;
    const Eigen::VectorXd k3 = rate(m, d, x3, tau);
    const Eigen::VectorXd x4 = x + dt * k3;
    const Eigen::VectorXd k4 = rate(m, d, x4, tau);
    work += dt / 6 * (power(x) + 2 * power(x2) + 2 * power(x3) + power(x4));
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const State s1 = unpack(x, m.nj());
  const Momentum h1 = momentum(m, d, s1);
  EXPECT_NEAR((h1.P_I - h0.P_I).norm(), 0.0, 1e-9 * (1 + h0.P_I.norm()));
  EXPECT_NEAR((h1.L_I - h0.L_I).norm(), 0.0, 1e-9 * (1 + h0.L_I.norm()));
  crba(m, d, s1);
  const double T1 = 0.5 * phiDot(s1).dot(d.H * phiDot(s1));
  EXPECT_NEAR(T1 - T0, work, 1e-8 * (1 + T0 + std::abs(work)));
  EXPECT_GT(std::abs(work), 1e-3);  // the torques did work: the balance is not trivial
}

INSTANTIATE_TEST_SUITE_P(Robots, DynamicsOnModels,
                         ::testing::Values("zhang3dof.urdf", "wang7dof.urdf", "branched"),
                         [](const ::testing::TestParamInfo<std::string>& pinfo) {
                           std::string n = pinfo.param;
                           return n.substr(0, n.find('.'));
                         });

}  // namespace
}  // namespace grapple::model

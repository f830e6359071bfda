// Our model against Bullet's btMultiBody built from it: link poses, forward dynamics (H and C)
// to 1e-6 relative, the effective mass, and momentum conservation / base motion in a stepped
// world (Bullet integrates first order: checked by refining the step).
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <gtest/gtest.h>

#include <grapple/bullet/multibody.hpp>

#include "test_models.hpp"

namespace grapple::bullet {
namespace {

using model::Data;
using model::Model;
using model::State;
using model::test::randomState;
using model::test::robotPath;

Model loadNamed(const std::string& n) { return n == "branched" ? model::test::branchedModel() : model::loadUrdf(robotPath(n)); }

class BulletOnModels : public ::testing::TestWithParam<std::string> {};

TEST_P(BulletOnModels, StateRoundTripAndBodyPoses) {
  const Model m = loadNamed(GetParam());
  Data d(m);
  auto mb = buildMultiBody(m);
  std::mt19937 rng(51);
  for (int trial = 0; trial < 20; ++trial) {
    const State s = randomState(m, rng);
    setMultiBodyState(*mb, m, s);
    State back;
    getMultiBodyState(*mb, m, back);
    EXPECT_NEAR((back.p_B_I - s.p_B_I).norm(), 0.0, 1e-12);
    EXPECT_NEAR(back.q_IB.angularDistance(s.q_IB), 0.0, 1e-7);
    EXPECT_NEAR((back.v_B_I - s.v_B_I).norm(), 0.0, 1e-12);
    EXPECT_NEAR((back.w_B_I - s.w_B_I).norm(), 0.0, 1e-12);
    EXPECT_NEAR((back.theta_rad - s.theta_rad).norm(), 0.0, 1e-15);
    EXPECT_NEAR((back.theta_dot_rad_s - s.theta_dot_rad_s).norm(), 0.0, 1e-15);
    model::forwardKinematics(m, d, s);
    for (int b = 0; b < m.bodyCount(); ++b) {
      const Eigen::Isometry3d X = bodyPose(*mb, m, b);
      EXPECT_NEAR((X.translation() - d.p_I[static_cast<std::size_t>(b)]).norm(), 0.0, 1e-10) << "body " << b;
      EXPECT_NEAR((X.linear() - d.R_I[static_cast<std::size_t>(b)]).norm(), 0.0, 1e-10) << "body " << b;
    }
  }
}

TEST_P(BulletOnModels, ForwardDynamicsAgreesWithBullet) {
  const Model m = loadNamed(GetParam());
  Data d(m);
  auto mb = buildMultiBody(m);
  std::mt19937 rng(52);
  std::normal_distribution<double> n(0.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const State s = randomState(m, rng, trial < 25 ? 0.5 : 2.0);
    Eigen::VectorXd tau(m.nv());
    for (int k = 0; k < m.nv(); ++k) tau[k] = (k < 6 ? 20.0 : 5.0) * n(rng);
    if (trial % 5 == 0) tau.setZero();  // pure Coriolis/centrifugal
    ASSERT_TRUE(model::forwardDynamics(m, d, s, tau));
    Eigen::VectorXd a_bt(m.nv());
    bulletForwardDynamics(*mb, m, s, tau, a_bt);
    const double rel = (d.phi_ddot - a_bt).norm() / a_bt.norm();
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 1e-6) << "trial " << trial << "\nours   " << d.phi_ddot.transpose() << "\nbullet " << a_bt.transpose();
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", worst);
  RecordProperty("worst_relative_error", buf);
  std::printf("%s: worst relative acceleration difference %s\n", GetParam().c_str(), buf);
}

TEST_P(BulletOnModels, EffectiveMassAgreesWithBulletResponseToAForce) {
  const Model m = loadNamed(GetParam());
  Data d(m);
  auto mb = buildMultiBody(m);
  std::mt19937 rng(53);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const model::PointRef ee = m.point("ee");
  Eigen::MatrixXd J(6, m.nv());
  for (int trial = 0; trial < 20; ++trial) {
    State s = randomState(m, rng);
    s.v_B_I.setZero();
    s.w_B_I.setZero();
    s.theta_dot_rad_s.setZero();  // at rest: point acceleration = J phi_ddot exactly
    const Eigen::Vector3d un = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const double m_e = model::effectiveMass(m, d, s, ee, un);
    // a unit force along u at the end-effector point, applied to Bullet's link at its CoM plus
    // the moment of the offset
    model::forwardKinematics(m, d, s);
    const Eigen::Vector3d p = model::pointPose(m, d, ee).translation();
    setMultiBodyState(*mb, m, s);
    mb->clearForcesAndTorques();
    const Eigen::Vector3d c = d.c_I[static_cast<std::size_t>(ee.body)];
    const Eigen::Vector3d mom = (p - c).cross(un);
    if (ee.body == 0) {
      mb->addBaseForce(btVector3(un.x(), un.y(), un.z()));
      mb->addBaseTorque(btVector3(mom.x(), mom.y(), mom.z()));
    } else {
      mb->addLinkForce(ee.body - 1, btVector3(un.x(), un.y(), un.z()));
      mb->addLinkTorque(ee.body - 1, btVector3(mom.x(), mom.y(), mom.z()));
    }
    const int n = 6 + mb->getNumDofs();
    Eigen::VectorXd before(n), after(n);
    for (int k = 0; k < n; ++k) before[k] = mb->getVelocityVector()[k];
    btAlignedObjectArray<btScalar> sr;
    btAlignedObjectArray<btVector3> sv;
    btAlignedObjectArray<btMatrix3x3> sm;
    mb->computeAccelerationsArticulatedBodyAlgorithmMultiDof(1.0, sr, sv, sm, false, false, false);
    for (int k = 0; k < n; ++k) after[k] = mb->getVelocityVector()[k];
    Eigen::VectorXd a(m.nv());
    accelerationsFromBullet(m, s, after - before, a);
    mb->clearForcesAndTorques();
    model::pointJacobian(m, d, ee, J);
    const double response = un.dot(J.topRows<3>() * a);  // u^T J_v H^-1 J_v^T u
    EXPECT_NEAR(response * m_e, 1.0, 1e-7) << "m_e " << m_e << " Bullet 1/response " << 1.0 / response;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, BulletOnModels, ::testing::Values("zhang3dof.urdf", "wang7dof.urdf", "branched"),
                         [](const ::testing::TestParamInfo<std::string>& pinfo) {
                           std::string nm = pinfo.param;
                           return nm.substr(0, nm.find('.'));
                         });

// Steps a Bullet world with joint torques and returns the worst momentum deviation and the
// final mismatch between Bullet's base twist and the one momentum conservation implies.
std::pair<double, double> runStepped(const Model& m, const State& s0, const Eigen::VectorXd& tau_j, double dt, double T) {
  OrbitWorld w;
  EXPECT_EQ(w.world->getGravity().length(), 0.0);
  auto mb = buildMultiBody(m);
  w.world->addMultiBody(mb.get());
  setMultiBodyState(*mb, m, s0);
  Data d(m);
  const model::Momentum h0 = model::momentum(m, d, s0);
  double worst = 0.0;
  State s;
  const int steps = static_cast<int>(std::lround(T / dt));
  for (int i = 0; i < steps; ++i) {
    for (int k = 0; k < m.nj(); ++k) mb->addJointTorque(k, tau_j[k] * std::cos(3.0 * i * dt + k));
    w.world->stepSimulation(dt, 0, dt);
    getMultiBodyState(*mb, m, s);
    const model::Momentum h = model::momentum(m, d, s);
    worst = std::max(worst, std::max((h.P_I - h0.P_I).norm(), (h.L_I - h0.L_I).norm()));
  }
  const model::Vector6d vb = model::baseTwistFromMomentum(m, d, s, h0);
  const double twist_err = (vb.head<3>() - s.v_B_I).norm() + (vb.tail<3>() - s.w_B_I).norm();
  w.world->removeMultiBody(mb.get());
  return {worst, twist_err};
}

TEST(BulletWorld, SteppedMotionConservesMomentumAndFollowsTheMomentumBaseTwist) {
  for (const std::string name : {"wang7dof.urdf", "zhang3dof.urdf"}) {
    const Model m = model::loadUrdf(robotPath(name));
    std::mt19937 rng(61);
    const State s0 = randomState(m, rng, 0.2);
    Data d(m);
    const model::Momentum h0 = model::momentum(m, d, s0);
    const double hscale = h0.P_I.norm() + h0.L_I.norm();
    ASSERT_GT(hscale, 1.0);  // non-zero momentum: the drift term is exercised
    Eigen::VectorXd tau = Eigen::VectorXd::Constant(m.nj(), 2.0);
    const auto coarse = runStepped(m, s0, tau, 2e-3, 2.0);
    const auto fine = runStepped(m, s0, tau, 5e-4, 2.0);
    // momentum: conserved to a small fraction, and the error shrinks with the step
    EXPECT_LT(fine.first, 1e-3 * hscale) << name;
    EXPECT_LT(fine.first, 0.5 * coarse.first + 1e-9 * hscale) << name << " coarse " << coarse.first << " fine " << fine.first;
    // base twist after 2 s of torque-driven motion = the twist momentum conservation gives
    EXPECT_LT(fine.second, 1e-3) << name;
    EXPECT_LT(fine.second, 0.5 * coarse.second + 1e-9) << name << " coarse " << coarse.second << " fine " << fine.second;
    std::printf("%s: momentum error %.3g (dt 2e-3) %.3g (dt 5e-4) of |P|+|L| %.3g; base twist error %.3g / %.3g\n",
                name.c_str(), coarse.first, fine.first, hscale, coarse.second, fine.second);
  }
}

// x_e from Bullet's link pose vs x_e integrated from J_f theta_dot + drift, where only Bullet's
// base pose and joint angles/rates enter (the base twist is the one the initial momentum implies).
double endEffectorMismatch(const Model& m, const State& s0, double dt, double T) {
  OrbitWorld w;
  auto mb = buildMultiBody(m);
  w.world->addMultiBody(mb.get());
  setMultiBodyState(*mb, m, s0);
  Data d(m);
  const model::Momentum h0 = model::momentum(m, d, s0);
  const model::PointRef ee = m.point("ee");
  model::forwardKinematics(m, d, s0);
  Eigen::Vector3d x = model::pointPose(m, d, ee).translation();
  Eigen::MatrixXd Jf(6, m.nj());
  model::Vector6d drift;
  State s;
  auto eeRate = [&](State st) {
    const model::Vector6d vb = model::baseTwistFromMomentum(m, d, st, h0);
    st.v_B_I = vb.head<3>();
    st.w_B_I = vb.tail<3>();
    model::generalizedJacobian(m, d, st, ee, Jf, drift);
    return Eigen::Vector3d((Jf * st.theta_dot_rad_s + drift).head<3>());
  };
  Eigen::Vector3d v_prev = eeRate(s0);
  const int steps = static_cast<int>(std::lround(T / dt));
  for (int i = 0; i < steps; ++i) {
    for (int k = 0; k < m.nj(); ++k) mb->addJointTorque(k, 2.0 * std::sin(2.0 * i * dt + k));
    w.world->stepSimulation(dt, 0, dt);
    getMultiBodyState(*mb, m, s);
    const Eigen::Vector3d v = eeRate(s);
    x += 0.5 * dt * (v + v_prev);  // trapezoid
    v_prev = v;
  }
  const Eigen::Isometry3d X = bodyPose(*mb, m, ee.body);
  const Eigen::Vector3d x_bullet = X.translation() + X.linear() * ee.p_body_m;
  model::forwardKinematics(m, d, s0);
  const double moved = (x_bullet - model::pointPose(m, d, ee).translation()).norm();
  EXPECT_GT(moved, 0.02);  // the end-effector really moved
  w.world->removeMultiBody(mb.get());
  return (x - x_bullet).norm();
}

TEST(BulletWorld, GeneralizedJacobianPredictsBulletEndEffectorMotion) {
  for (const std::string name : {"wang7dof.urdf", "zhang3dof.urdf"}) {
    const Model m = model::loadUrdf(robotPath(name));
    std::mt19937 rng(62);
    State rest = randomState(m, rng, 0.0);  // zero momentum
    State moving = randomState(m, rng, 0.1);  // non-zero momentum: drift term
    for (const State& s0 : {rest, moving}) {
      const double e1 = endEffectorMismatch(m, s0, 2e-3, 2.0);
      const double e2 = endEffectorMismatch(m, s0, 5e-4, 2.0);
      const double e3 = endEffectorMismatch(m, s0, 1.25e-4, 2.0);
      std::printf("%s: J_f end-effector mismatch after 2 s: %.3g m (dt 2e-3), %.3g (5e-4), %.3g (1.25e-4)\n",
                  name.c_str(), e1, e2, e3);
      // Bullet integrates first order: the mismatch must fall ~4x per 4x smaller step (a wrong
      // J_f or drift would leave a step-independent residual).
      EXPECT_LT(e2, 0.3 * e1) << name;
      EXPECT_LT(e3, 0.3 * e2) << name;
      EXPECT_LT(e3, 1e-3) << name;
    }
  }
}

}  // namespace
}  // namespace grapple::bullet

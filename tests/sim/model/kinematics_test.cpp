// Forward kinematics against closed forms, point Jacobians and J_dot*phi_dot against finite
// differences of forward kinematics along the exact constant-velocity motion.
#include <gtest/gtest.h>

#include "test_models.hpp"

namespace grapple::model {
namespace {

using test::randomState;
using test::robotPath;

// Exact configuration after time t at constant phi_dot: p + t v, exp(t [w]) R, theta + t theta_dot.
State advance(const State& s, double t) {
  State r = s;
  r.p_B_I = s.p_B_I + t * s.v_B_I;
  const double wn = s.w_B_I.norm();
  if (wn > 0.0) r.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(t * wn, s.w_B_I / wn)) * s.q_IB;
  r.theta_rad = s.theta_rad + t * s.theta_dot_rad_s;
  return r;
}

Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

TEST(Kinematics, Zhang3DofEndEffectorClosedForm) {
  const Model m = loadUrdf(robotPath("zhang3dof.urdf"));
  Data d(m);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int trial = 0; trial < 20; ++trial) {
    State s = m.zeroState();
    const double t1 = u(rng), t2 = u(rng), t3 = u(rng);
    s.theta_rad << t1, t2, t3;
    forwardKinematics(m, d, s);
    const Eigen::Vector3d ee = pointPose(m, d, m.point("ee")).translation();
    const Eigen::Vector3d expect(0.6 + 1.4 * std::cos(t1) + 1.6 * std::cos(t1 + t2) + 0.5 * std::cos(t1 + t2 + t3),
                                 1.4 * std::sin(t1) + 1.6 * std::sin(t1 + t2) + 0.5 * std::sin(t1 + t2 + t3), 0.0);
    EXPECT_NEAR((ee - expect).norm(), 0.0, 1e-12);
    // link 2 CoM at mid-length
    const Eigen::Vector3d c2(0.6 + 1.4 * std::cos(t1) + 0.8 * std::cos(t1 + t2), 1.4 * std::sin(t1) + 0.8 * std::sin(t1 + t2), 0);
    EXPECT_NEAR((d.c_I[2] - c2).norm(), 0.0, 1e-12);
  }
}

class KinematicsOnModels : public ::testing::TestWithParam<std::string> {
 protected:
  Model load() const {
    return GetParam() == "branched" ? test::branchedModel() : loadUrdf(robotPath(GetParam()));
  }
  std::string tip() const { return "ee"; }
};

TEST_P(KinematicsOnModels, PointJacobianMatchesFiniteDifferences) {
  const Model m = load();
  Data d(m), d2(m);
  std::mt19937 rng(11);
  Eigen::MatrixXd J(6, m.nv());
  for (int trial = 0; trial < 10; ++trial) {
    const State s = randomState(m, rng);
    forwardKinematics(m, d, s);
    for (int b = 0; b < m.bodyCount(); ++b) {
      PointRef pt{b, Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Matrix3d::Identity()};
      if (b == m.bodyIndex(tip())) pt = m.point(tip(), {0.01, 0.02, 0.0});
      pointJacobian(m, d, pt, J);
      const Eigen::Isometry3d X0 = pointPose(m, d, pt);
      const double h = 1e-6;
      for (int k = 0; k < m.nv(); ++k) {
        // one-coordinate motion of +-h with phi_dot = e_k
        State sk = s;
        sk.v_B_I.setZero();
        sk.w_B_I.setZero();
        sk.theta_dot_rad_s.setZero();
        if (k < 3) sk.v_B_I[k] = 1.0;
        else if (k < 6) sk.w_B_I[k - 3] = 1.0;
        else sk.theta_dot_rad_s[k - 6] = 1.0;
        forwardKinematics(m, d2, advance(sk, h));
        const Eigen::Isometry3d Xp = pointPose(m, d2, pt);
        forwardKinematics(m, d2, advance(sk, -h));
        const Eigen::Isometry3d Xm = pointPose(m, d2, pt);
        Vector6d fd;
        fd.head<3>() = (Xp.translation() - Xm.translation()) / (2 * h);
        fd.tail<3>() = rotationLog(Xp.linear() * Xm.linear().transpose()) / (2 * h);
        EXPECT_NEAR((J.col(k) - fd).norm(), 0.0, 1e-7) << "body " << b << " column " << k;
      }
      // velocity = J phi_dot
      Eigen::VectorXd phid(m.nv());
      phid << s.v_B_I, s.w_B_I, s.theta_dot_rad_s;
      EXPECT_NEAR((pointVelocity(m, d, pt) - J * phid).norm(), 0.0, 1e-12);
      EXPECT_NEAR((X0.translation() - (d.p_I[static_cast<std::size_t>(b)] + d.R_I[static_cast<std::size_t>(b)] * pt.p_body_m)).norm(), 0.0, 1e-15);
    }
  }
}

TEST_P(KinematicsOnModels, JacobianDotTimesVMatchesFiniteDifferences) {
  const Model m = load();
  Data d(m), d2(m);
  std::mt19937 rng(12);
  const PointRef pt = m.point(tip(), {0.03, -0.01, 0.02});
  for (int trial = 0; trial < 10; ++trial) {
    const State s = randomState(m, rng, 1.0);
    const Vector6d jdv = pointJacobianDotTimesV(m, d, s, pt);
    const double h = 1e-5;
    forwardKinematics(m, d2, advance(s, h));
    const Vector6d vp = pointVelocity(m, d2, pt);
    forwardKinematics(m, d2, advance(s, -h));
    const Vector6d vm = pointVelocity(m, d2, pt);
    const Vector6d fd = (vp - vm) / (2 * h);
    EXPECT_NEAR((jdv - fd).norm(), 0.0, 1e-6 * (1.0 + fd.norm())) << jdv.transpose() << "\n" << fd.transpose();
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, KinematicsOnModels,
                         ::testing::Values("zhang3dof.urdf", "wang7dof.urdf", "branched"),
                         [](const ::testing::TestParamInfo<std::string>& pinfo) {
                           std::string n = pinfo.param;
                           return n.substr(0, n.find('.'));
                         });

TEST(InverseKinematics, ReachesPositionAndPoseOnWang7Dof) {
  const Model m = loadUrdf(robotPath("wang7dof.urdf"));
  Data d(m);
  std::mt19937 rng(5);
  const PointRef ee = m.point("ee");
  int converged = 0;
  for (int trial = 0; trial < 10; ++trial) {
    State goal = randomState(m, rng);
    goal.theta_rad *= 0.5;  // a reachable, not-too-folded target
    forwardKinematics(m, d, goal);
    const Eigen::Isometry3d X_target = pointPose(m, d, ee);
    State s = goal;
    s.theta_rad = goal.theta_rad + 0.2 * Eigen::VectorXd::Ones(m.nj());
    const IkResult r = inverseKinematicsPose(m, d, s, ee, X_target);
    if (r.converged) {
      ++converged;
      forwardKinematics(m, d, s);
      const Eigen::Isometry3d X = pointPose(m, d, ee);
      EXPECT_LT((X.translation() - X_target.translation()).norm(), 1e-7);
      EXPECT_LT((X.linear() - X_target.linear()).norm(), 1e-6);
      EXPECT_TRUE((s.theta_rad.array() <= m.jointUpperLimits_rad().array()).all());
    }
    State sp = goal;
    sp.theta_rad.setZero();
    const IkResult rp = inverseKinematicsPosition(m, d, sp, ee, X_target.translation());
    EXPECT_TRUE(rp.converged) << rp.error;
  }
  std::printf("pose IK converged in %d of 10 trials\n", converged);
  EXPECT_EQ(converged, 10);
}

TEST(InverseKinematics, RespectsJointLimits) {
  ModelBuilder b;
  b.setBase("base", test::inertia(10, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), {1, 1, 1}));
  b.addRevolute("j", "base", Eigen::Isometry3d::Identity(), {0, 0, 1}, "arm",
                test::inertia(1, {0.5, 0, 0}, Eigen::Matrix3d::Identity(), {0.01, 0.1, 0.1}), -0.5, 0.5);
  b.addFixed("f", "arm", test::pose({1, 0, 0}, Eigen::Matrix3d::Identity()), "ee");
  const Model m = b.finalize();
  Data d(m);
  State s = m.zeroState();
  const IkResult r = inverseKinematicsPosition(m, d, s, m.point("ee"), {0.0, 1.0, 0.0});  // needs 90 deg
  EXPECT_FALSE(r.converged);
  EXPECT_NEAR(s.theta_rad[0], 0.5, 1e-12);
}

TEST(Kinematics, WrongStateSizeThrows) {
  const Model m = loadUrdf(robotPath("zhang3dof.urdf"));
  Data d(m);
  State s = m.zeroState();
  s.theta_rad.resize(7);
  EXPECT_THROW(forwardKinematics(m, d, s), ModelError);
  EXPECT_THROW(crba(m, d, s), ModelError);
}

}  // namespace
}  // namespace grapple::model

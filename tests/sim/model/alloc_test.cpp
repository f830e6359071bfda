// No allocation after Data is built: malloc/calloc/realloc are interposed in this test binary
// (glibc; Eigen allocates through malloc, operator new ends there too) and counted while every
// algorithm runs.
#include <gtest/gtest.h>

#include <grapple/test_support/alloc_counter.hpp>

#include "test_models.hpp"

namespace grapple::model {
namespace {

TEST(Allocation, AlgorithmsDoNotAllocateAfterDataIsBuilt) {
  for (const std::string name : {"wang7dof.urdf", "zhang3dof.urdf"}) {
    const Model m = loadUrdf(test::robotPath(name));
    Data d(m);
    std::mt19937 rng(3);
    State s = test::randomState(m, rng);
    const PointRef ee = m.point("ee");
    Eigen::MatrixXd J(6, m.nv()), Jf(6, m.nj());
    Eigen::VectorXd tau = Eigen::VectorXd::Ones(m.nv()), qdd = Eigen::VectorXd::Ones(m.nv());
    Vector6d drift;
    const Eigen::Vector3d u(0.0, 0.6, 0.8);
    Eigen::Isometry3d X_target = Eigen::Isometry3d::Identity();
    {
      forwardKinematics(m, d, s);
      X_target = pointPose(m, d, ee);
    }
    State s_ik = s;
    const long before = test_support::allocationCount();
    double sink = 0.0;
    for (int rep = 0; rep < 3; ++rep) {
      forwardKinematics(m, d, s);
      sink += pointPose(m, d, ee).translation().x() + pointVelocity(m, d, ee).norm();
      pointJacobian(m, d, ee, J);
      sink += pointJacobianDotTimesV(m, d, s, ee).norm();
      crba(m, d, s);
      nonlinearEffects(m, d, s);
      sink += rnea(m, d, s, qdd).norm();
      sink += forwardDynamics(m, d, s, tau) ? 1.0 : 0.0;
      sink += centerOfMass(m, d, s).norm() + momentum(m, d, s).L_I.norm();
      generalizedJacobian(m, d, s, ee, Jf, drift);
      computeDynamics(m, d, s);
      generalizedJacobianFromDynamics(m, d, s, ee, Jf, drift);
      sink += effectiveMassFromDynamics(m, d, ee, u);
      sink += baseTwistFromMomentum(m, d, s, Momentum{}).norm();
      const double m_e = effectiveMass(m, d, s, ee, u);
      sink += integratedEffectiveMass(m_e, 20.0, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.1, 0, 0), u);
      s_ik.theta_rad = s.theta_rad * 0.9;
      sink += inverseKinematicsPose(m, d, s_ik, ee, X_target).error;
      sink += inverseKinematicsPosition(m, d, s_ik, ee, X_target.translation()).error;
    }
    const long after = test_support::allocationCount();
    EXPECT_EQ(after - before, 0) << name << " allocated " << (after - before) << " times (sink " << sink << ")";
  }
}

TEST(Allocation, CounterWorks) {
  const long before = test_support::allocationCount();
  {
    Eigen::MatrixXd big(7, 9);  // Eigen's heap path
    big.setOnes();
    std::vector<double> v(100);  // operator new path
    v[3] = big.sum();
    EXPECT_GT(v[3], 0.0);
  }
  EXPECT_GE(test_support::allocationCount() - before, 2);
}

}  // namespace
}  // namespace grapple::model

// No allocation in the plant's step loop once warmed up: malloc/calloc/realloc are interposed in
// this test binary (glibc; Eigen, Bullet's btAlignedAlloc and operator new end there) and counted
// while the plant steps, takes commands and is measured, out of contact and through an impact.
#include <gtest/gtest.h>

#include <grapple/test_support/alloc_counter.hpp>

#include <grapple/plant/impact_experiment.hpp>
#include <grapple/plant/plant.hpp>
#include <grapple/scenario/scenario.hpp>

namespace grapple::plant {
namespace {

TEST(PlantAllocation, StepLoopDoesNotAllocateAfterWarmUp) {
  scenario::Scenario s = scenario::loadScenario(std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/wang7dof-20.yaml");
  s.contact.latch = false;
  Plant p(s);
  Actuation a;
  a.joint_torque_Nm = Eigen::VectorXd::Constant(7, 0.05);
  double sink = 0;
  auto loop = [&](int steps) {
    for (int k = 0; k < steps; ++k) {
      a.joint_torque_Nm[k % 7] = 0.05 * ((k / 7) % 2 ? 1 : -1);
      p.setActuation(a);
      ASSERT_TRUE(p.step(p.dt_s()));
      sink += p.robot().P_I.x() + p.target().w_T_I.y() + p.contact().gap_m;
    }
  };
  // Out of contact.
  p.setTargetState(Eigen::Vector3d(100, 100, 100), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
                   Eigen::Vector3d::Zero());
  loop(50);
  long before = test_support::allocationCount();
  loop(500);
  EXPECT_EQ(test_support::allocationCount() - before, 0) << "out of contact";
  // Through impacts (one to warm up; episodes_ has capacity for 16).
  setUpImpact(p, s.robot.theta0_rad, 0.05, 1e-7);
  loop(20);
  ASSERT_GE(p.episodes().size(), 1u);
  const long before_setup = test_support::allocationCount();
  setUpImpact(p, s.robot.theta0_rad, 0.05, 1e-7);
  EXPECT_GT(test_support::allocationCount() - before_setup, 0) << "the counter must see setUpImpact's model::Data";
  before = test_support::allocationCount();
  loop(20);
  EXPECT_EQ(test_support::allocationCount() - before, 0) << "through an impact";
  ASSERT_GE(p.episodes().size(), 2u);
  EXPECT_GT(p.contactSubsteps(), 0u);
}

}  // namespace
}  // namespace grapple::plant

// No heap allocation in a control call: malloc/calloc/realloc are interposed in this binary
// (tests/support alloc_counter) and counted across many calls after a warm-up. Built once
// (allocating): the models, data and reference; then only calls.
#include <gtest/gtest.h>

#include <grapple/test_support/alloc_counter.hpp>

#include "capture_case.hpp"
#include "grapple/control/coordination.hpp"
#include "grapple/control/joint_tracking.hpp"
#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/paper_cases.hpp"

namespace gc = grapple::control;
namespace gd = grapple::detumble;
namespace gm = grapple::model;
namespace gt = grapple::control::testing;

TEST(Allocation, NoneInAControlCall) {
  const gt::CaptureCase c = gt::makeCaptureCase("wang7dof-20.yaml");
  gd::DetumbleProblem p = gd::paperCase("20");
  const gd::DetumbleResult plan = gd::solveDetumble(p, {});
  ASSERT_EQ(plan.status, gd::DetumbleStatus::kSolved);
  const gc::CoordinationModel cm(*c.robot, c.ee, gc::targetEstimate(c.sc), c.grasp);
  gc::CoordinationData cd(cm);
  gc::CoordinationSettings cs = gc::coordinationSettingsFromScenario(c.sc);
  cs.nullspace_damping_per_s = 1.0;  // every branch
  gc::CoordinationReference ref{plan.path, c.state.q_IB};
  const gm::Model& m = *c.robot;
  gc::JointTrackingData jd(m);
  gc::JointTrackingSettings js;
  gc::JointReference jr;
  jr.theta_rad = c.state.theta_rad;
  jr.theta_dot_rad_s = jr.theta_ddot_rad_s2 = Eigen::VectorXd::Zero(m.nj());
  gc::coordinationControl(cm, cs, ref, cd, c.state, 0.0);  // warm-up
  gc::jointTrackingControl(m, js, jd, c.state, jr);

  const long before = grapple::test_support::allocationCount();
  for (int k = 0; k < 100; ++k) {
    const gc::CoordinationResult r = gc::coordinationControl(cm, cs, ref, cd, c.state, 0.05 * k);
    EXPECT_EQ(r.status, gc::ControlStatus::kOk);
    js.base = k % 2 ? gc::BaseMode::kFree : gc::BaseMode::kHoldAttitude;
    gc::jointTrackingControl(m, js, jd, c.state, jr);
    gc::holdControl(m, js, jd, c.state, jr.theta_rad, c.state.q_IB);
  }
  const long after = grapple::test_support::allocationCount();
  EXPECT_EQ(after - before, 0);
  // The interposition works: a fresh Data allocates.
  const long b2 = grapple::test_support::allocationCount();
  { gc::CoordinationData fresh(cm); }
  EXPECT_GT(grapple::test_support::allocationCount() - b2, 0);
}

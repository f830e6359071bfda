// The force-limited approach (issue 15): with a contact force limit the planner flies the
// largest approach speed whose predicted (exact) peak force stays within it. On Zhang's planar
// case and on wang7dof-20, a limit at half the unconstrained prediction (computed here) is met
// to 1e-6; the speed is below the unconstrained one; a little faster would break the limit; the
// scenario's approach speed bounds the choice; bad limits are reported.
// The tolerance is the plan's own smoothness: zhang3dof's prediction is smooth in the speed (met
// to 1e-10), wang7dof-20's jitters by ~3e-5 relative under changes of the speed as small as
// 1e-17 (the null-space descent near its optimum; planner.cpp, Planner::plan), so it is met to
// that noise (1e-4 asserted; the issue asks for 1 %).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "grapple/capture/from_scenario.hpp"
#include "grapple/capture/planner.hpp"
#include "grapple/contact/contact_law.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::capture {
namespace {

struct Case {
  const char* scenario;
  double tol;  // relative, on the predicted peak vs the limit
};
class ForceLimit : public ::testing::TestWithParam<Case> {};

TEST_P(ForceLimit, HalfTheUnconstrainedPredictionIsMetByASlowerApproach) {
  const scenario::Scenario sc = scenario::loadScenario(std::string(GRAPPLE_SOURCE_DIR "/scenarios/") + GetParam().scenario + ".yaml");
  const Problem p = problemFromScenario(sc);
  ASSERT_FALSE(p.max_contact_force_n) << "the shipped scenario has no force limit";
  Planner planner(p.model, optionsFromScenario(sc));
  const PlanResult free = planner.plan(p);
  ASSERT_EQ(free.status, Status::kOk) << free.message;
  EXPECT_DOUBLE_EQ(free.approach_speed_m_s, p.approach_speed_m_s);
  EXPECT_FALSE(free.force_limited);
  const double f_free = free.optimized.fmax_n, s_free = p.approach_speed_m_s;

  Problem q = p;
  q.max_contact_force_n = 0.5 * f_free;
  const PlanResult r = planner.plan(q);
  std::printf("%s: unconstrained %.6g m/s -> %.6g N; limit %.6g N -> %.9g m/s, %.9g N (v0 %.9g m/s, M_ie %.6g kg "
              "vs %.6g kg), %d runs; predicted / limit - 1 = %.3e\n",
              GetParam().scenario, s_free, f_free, *q.max_contact_force_n, r.approach_speed_m_s, r.optimized.fmax_n,
              r.optimized.v0_m_s, r.optimized.iem_kg, free.optimized.iem_kg, r.speed_evaluations, r.optimized.fmax_n / *q.max_contact_force_n - 1.0);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_TRUE(r.force_limited);
  EXPECT_LE(r.optimized.fmax_n, *q.max_contact_force_n) << "within the limit";
  EXPECT_NEAR(r.optimized.fmax_n / *q.max_contact_force_n, 1.0, GetParam().tol);
  EXPECT_LT(r.approach_speed_m_s, s_free);
  EXPECT_LE(r.speed_evaluations, 25);
  // The published prediction is the exact peak at the plan's own IEM and v0 (relative approach:
  // v0 is the chosen speed up to the resolution's tracking).
  EXPECT_DOUBLE_EQ(r.optimized.fmax_n, contact::peakForceExact(q.contact_law, r.optimized.iem_kg, r.optimized.v0_m_s).force_n);
  EXPECT_NEAR(r.optimized.v0_m_s / r.approach_speed_m_s, 1.0, 1e-3);
  EXPECT_NEAR(r.baseline.v0_m_s / r.approach_speed_m_s, 1.0, 1e-3) << "the baseline flies the same speed";

  // Independently: plans at the chosen speed without a limit give the same prediction, and one
  // 10 tol faster breaks the limit (the largest speed, to the tolerance).
  Problem at = p;
  at.approach_speed_m_s = r.approach_speed_m_s;
  EXPECT_DOUBLE_EQ(planner.plan(at).optimized.fmax_n, r.optimized.fmax_n);
  at.approach_speed_m_s = r.approach_speed_m_s * (1.0 + 10.0 * GetParam().tol);
  EXPECT_GT(planner.plan(at).optimized.fmax_n, *q.max_contact_force_n);

  // A limit above the prediction at the scenario's speed: that speed (its upper bound) stands.
  q.max_contact_force_n = 2.0 * f_free;
  const PlanResult bounded = planner.plan(q);
  ASSERT_EQ(bounded.status, Status::kOk) << bounded.message;
  EXPECT_FALSE(bounded.force_limited);
  EXPECT_DOUBLE_EQ(bounded.approach_speed_m_s, s_free);
  EXPECT_DOUBLE_EQ(bounded.optimized.fmax_n, f_free);
  EXPECT_EQ(bounded.speed_evaluations, 1);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, ForceLimit, ::testing::Values(Case{"zhang3dof", 1e-6}, Case{"wang7dof-20", 1e-4}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string n = i.param.scenario;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

// Without an upper bound (the scenario gave no approach speed) the limit alone decides, above
// the shipped speed too.
TEST(ForceLimit, UnboundedSpeedFollowsTheLimitUpwards) {
  const scenario::Scenario sc = scenario::loadScenario(GRAPPLE_SOURCE_DIR "/scenarios/zhang3dof.yaml");
  Problem p = problemFromScenario(sc);
  Planner planner(p.model, optionsFromScenario(sc));
  const double f_free = planner.plan(p).optimized.fmax_n;
  p.approach_speed_m_s = std::numeric_limits<double>::infinity();
  p.max_contact_force_n = 1.5 * f_free;
  const PlanResult r = planner.plan(p);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_TRUE(r.force_limited);
  EXPECT_GT(r.approach_speed_m_s, 0.2);
  EXPECT_LE(r.optimized.fmax_n, *p.max_contact_force_n);
  EXPECT_NEAR(r.optimized.fmax_n / *p.max_contact_force_n, 1.0, 1e-6);
}

TEST(ForceLimit, BadLimitsAreBadProblems) {
  const scenario::Scenario sc = scenario::loadScenario(GRAPPLE_SOURCE_DIR "/scenarios/zhang3dof.yaml");
  Problem p = problemFromScenario(sc);
  Planner planner(p.model, optionsFromScenario(sc));
  for (const double f : {0.0, -5.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    p.max_contact_force_n = f;
    const PlanResult r = planner.plan(p);
    EXPECT_EQ(r.status, Status::kBadProblem) << f;
    EXPECT_NE(r.message.find("force limit"), std::string::npos) << r.message;
  }
}

}  // namespace
}  // namespace grapple::capture

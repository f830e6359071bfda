// The force-limited approach (issue 15) as a mission: zhang3dof (the paper's case) and
// wang7dof-20 (the whole mission, to STABILIZED) with capture.max_contact_force_n
// at half the unconstrained prediction (computed here with the planner on the scenario's initial
// state, as the capture planner's first plan is). The five participants fly it; the plan's
// prediction meets the limit, and the plant's measured peak (contact_event peak_force_N in the
// SQLite log) is within 10 % of it.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "grapple/capture/from_scenario.hpp"
#include "grapple/capture/planner.hpp"
#include "grapple/scenario/scenario.hpp"
#include "grapple/test_support/scenario_copy.hpp"
#include "mission_checks.hpp"

using namespace mission_checks;

namespace {

void flyAtHalfThePredictedPeak(const std::string& name, const std::string& outcome) {
  const grapple::scenario::Scenario sc = grapple::scenario::loadScenario(scenarioFile(name));
  const grapple::capture::Problem p = grapple::capture::problemFromScenario(sc);
  const grapple::capture::PlanResult free = grapple::capture::plan(p, grapple::capture::optionsFromScenario(sc));
  ASSERT_EQ(free.status, grapple::capture::Status::kOk) << free.message;
  const double limit = 0.5 * free.optimized.fmax_n;

  char dir[] = "/tmp/grapple_force_limit_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  char line[64];
  std::snprintf(line, sizeof line, "max_contact_force_n: %.17g", limit);
  const std::string file = grapple::test_support::writeScenarioWithKey(scenarioFile(name), dir, "capture", line,
                                                                       name + "-force-limit.yaml");
  const Launched l = launchFile(file, name + "-force", "--dds cyclonedds");
  std::printf("[grapple-launch %s, limit %.6g N] %s\n", name.c_str(), limit, l.summary.dump().c_str());
  ASSERT_EQ(l.rc, 0) << l.summary.dump() << "\n" << l.err;
  const nlohmann::json& s = l.summary;
  EXPECT_EQ(s["outcome"], outcome);
  EXPECT_DOUBLE_EQ(s["max_contact_force_n"].get<double>(), limit);
  EXPECT_LE(s["predicted_fmax_n"].get<double>(), limit * (1.0 + 1e-9)) << "the plan flown meets the limit";
  EXPECT_NEAR(s["predicted_fmax_n"].get<double>() / limit, 1.0, 1e-3);
  EXPECT_LT(s["predicted_contact_velocity_m_s"].get<double>(), free.optimized.v0_m_s) << "a slower approach";
  expectContactAsPlanned(s, 0.01);
  EXPECT_EQ(s["samples_lost"], 0);
  // From the log alone: the plant's peak over its contact events.
  const double logged = sqliteDouble(
      l.log, "select max(json_extract(payload, '$.peak_force_N')) from samples where topic = 'grapple/contact_event'");
  std::printf("limit %.1f N (unconstrained prediction %.1f N at %.3f m/s): planned %.4f m/s, predicted %.1f N, "
              "measured %.1f N (%+.2f %%)\n",
              limit, free.optimized.fmax_n, free.optimized.v0_m_s, s["predicted_contact_velocity_m_s"].get<double>(),
              s["predicted_fmax_n"].get<double>(), logged, 100.0 * (logged / limit - 1.0));
  EXPECT_NEAR(logged / limit, 1.0, 0.10) << "measured peak within 10 % of the limit";
  EXPECT_NEAR(logged, s["measured_fmax_n"].get<double>(), 1e-9 * logged);
  if (!::testing::Test::HasFailure()) {
    std::remove(l.log.c_str());
    std::filesystem::remove_all(dir);
  }
}

}  // namespace

TEST(MissionForceLimit, Zhang3dofAtHalfThePredictedPeakForce) { flyAtHalfThePredictedPeak("zhang3dof", "CAPTURED"); }

TEST(MissionForceLimit, Wang7dof20AtHalfThePredictedPeakForce) { flyAtHalfThePredictedPeak("wang7dof-20", "STABILIZED"); }

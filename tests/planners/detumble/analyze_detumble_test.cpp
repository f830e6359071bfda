// grapple-analyze detumble, run as a binary (issue 6, part 3): one JSON object with the
// documented keys, the done-criteria from the command line, and flag errors.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "grapple/detumble/bezier_path.hpp"
#include "grapple/test_support/run_command.hpp"

namespace {

using CliRun = grapple::test_support::CommandResult;

CliRun analyze(const std::string& args) {
  return grapple::test_support::runCommand(std::string(GRAPPLE_BIN_DIR) +
                                           "/grapple-analyze detumble " + args);
}

const std::string kScenarios = GRAPPLE_SOURCE_DIR "/scenarios/";

// Bang-bang time of the 20 % case from detumble.md §5: I_zz w / tau = 15.408 * 0.06 / 0.6.
constexpr double kBangBang20 = 15.408 * 0.06 / 0.6;

nlohmann::json runJson(const std::string& args) {
  const CliRun r = analyze(args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "one line: " << r.out;
  return nlohmann::json::parse(r.out);
}

// The returned control points, re-evaluated here through BezierPath (not the solver's check).
double densePeak(const nlohmann::json& j, const Eigen::Matrix3d& inertia) {
  grapple::detumble::BezierPath path;
  path.degree = j["degree"].get<int>();
  path.duration_s = j["T_s"].get<double>();
  path.control_points.resize(3, path.degree + 1);
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c <= path.degree; ++c)
      path.control_points(i, c) = j["control_points"][i][c].get<double>();
  double peak = 0.0;
  for (int k = 0; k <= 20000; ++k)
    peak = std::max(peak, path.torqueB(path.duration_s * k / 20000, inertia).cwiseAbs().maxCoeff());
  return peak;
}

}  // namespace

TEST(AnalyzeDetumble, JsonKeysAndTheQuarticBound) {
  const nlohmann::json j = runJson("--case 20 --weights 1,0");
  for (const char* key : {"T_s", "phi_f_rad", "control_points", "degree", "cost", "iterations",
                          "converged_iteration", "max_abs_torque_nm", "solve_time_s", "status"})
    ASSERT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["degree"], 4);
  ASSERT_EQ(j["control_points"].size(), 3u);
  for (const auto& row : j["control_points"]) EXPECT_EQ(row.size(), 5u);
  EXPECT_EQ(j["phi_f_rad"].size(), 3u);
  EXPECT_EQ(j["max_abs_torque_nm"].size(), 3u);
  for (const auto& t : j["max_abs_torque_nm"]) EXPECT_LE(t.get<double>(), 0.6 * (1 + 1e-12));
  EXPECT_EQ(j["iterations"], 100);
  EXPECT_GT(j["solve_time_s"].get<double>(), 0.0);
  // Within 3 % of the quartic bound (4/3) I w / tau (detumble.md §5: about 2.05 s).
  EXPECT_NEAR(j["T_s"].get<double>(), 4.0 / 3.0 * kBangBang20, 0.03 * 4.0 / 3.0 * kBangBang20);
  EXPECT_DOUBLE_EQ(j["cost"].get<double>(), j["T_s"].get<double>());  // w = (1, 0)
  const Eigen::Matrix3d I = Eigen::Vector3d(10.08, 14.616, 15.408).asDiagonal();
  EXPECT_LE(densePeak(j, I), 0.6 * (1 + 1e-9));
}

TEST(AnalyzeDetumble, DegreeEightWithinTenPercentOfBangBang) {
  const nlohmann::json j = runJson("--case 20 --weights 1,0 --degree 8 --seed 3");
  EXPECT_EQ(j["degree"], 8);
  for (const auto& row : j["control_points"]) EXPECT_EQ(row.size(), 9u);
  EXPECT_GE(j["T_s"].get<double>(), kBangBang20);
  EXPECT_LE(j["T_s"].get<double>(), 1.10 * kBangBang20);
  const Eigen::Matrix3d I = Eigen::Vector3d(10.08, 14.616, 15.408).asDiagonal();
  EXPECT_LE(densePeak(j, I), 0.6 * (1 + 1e-9));
}

TEST(AnalyzeDetumble, ScenarioConvergesWithin40IterationsAndRepeatAverages) {
  const nlohmann::json j = runJson("--scenario " + kScenarios + "wang7dof-20.yaml --repeat 3");
  EXPECT_EQ(j["status"], "solved");
  EXPECT_LE(j["converged_iteration"].get<int>(), 40);
  EXPECT_EQ(j["repeat"], 3);
  EXPECT_EQ(j["warm_start"], true);
  // The paper's random swarm is one flag away, and gives the same plan here.
  const nlohmann::json c =
      runJson("--scenario " + kScenarios + "wang7dof-20.yaml --no-warm-start");
  EXPECT_EQ(c["warm_start"], false);
  EXPECT_NEAR(c["cost"].get<double>(), j["cost"].get<double>(), 1e-6 * j["cost"].get<double>());
}

TEST(AnalyzeDetumble, BadFlagsNameTheFlag) {
  struct Case {
    const char* args;
    const char* names;
  };
  for (const Case& c : {Case{"", "--scenario"}, Case{"--case 30", "--case"},
                        Case{"--case 20 --weights 1", "--weights"},
                        Case{"--case 20 --degree 3", "degree"},
                        Case{"--case 20 --particles 0", "particles"},
                        Case{"--case 20 --repeat 0", "--repeat"},
                        Case{"--scenario /nonexistent.yaml", "/nonexistent.yaml"}}) {
    const CliRun r = analyze(c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << c.args << ": " << r.err;
  }
}

// grapple-analyze capture, run as a binary: one JSON object with the documented keys, the
// zhang3dof acceptance numbers (capture.md §5), and flag errors.
#include <gtest/gtest.h>

#include "grapple/test_support/run_command.hpp"
#include "grapple/test_support/scenario_copy.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using CliRun = grapple::test_support::CommandResult;

CliRun analyze(const std::string& args) {
  return grapple::test_support::runCommand(std::string(GRAPPLE_BIN_DIR) + "/grapple-analyze " + args);
}

const std::string kScenarios = GRAPPLE_SOURCE_DIR "/scenarios/";

TEST(AnalyzeCapture, Zhang3dofJson) {
  const CliRun r = analyze("capture --scenario " + kScenarios + "zhang3dof.yaml --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // exactly one JSON object: one line, parses whole
  ASSERT_EQ(r.out.find('\n'), r.out.size() - 1) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* run : {"baseline", "optimized"}) {
    for (const char* key : {"final_joints_deg", "iem_kg", "fmax_n", "final_ee_error_m", "min_joint_margin_deg"})
      ASSERT_TRUE(j[run].contains(key)) << run << "." << key;
    EXPECT_EQ(j[run]["final_joints_deg"].size(), 3u);
    EXPECT_LT(j[run]["final_ee_error_m"].get<double>(), 1e-3);
    EXPECT_GT(j[run]["min_joint_margin_deg"].get<double>(), 0.0);
  }
  EXPECT_GE(j["iem_reduction"].get<double>(), 0.75);   // paper 77.5 %
  EXPECT_GE(j["fmax_reduction"].get<double>(), 0.55);  // paper 57.9 %
  EXPECT_GT(j["plan_time_s"].get<double>(), 0.0);
  EXPECT_NEAR(j["iem_reduction"].get<double>(),
              1.0 - j["optimized"]["iem_kg"].get<double>() / j["baseline"]["iem_kg"].get<double>(), 1e-12);
}

// Zhang's Table 7 (capture.md §6) on the reconstructed 7-DOF robot: the 157 s straight line from
// [0, 90, 90, -90, 90, 90, 0] deg, the plain pseudo-inverse of the pose task as the baseline of
// both tasks. Paper: baseline [-0.81, 90.80, 68.96, -47.37, 67.83, 91.01, -0.92] deg, 17.24 kg,
// 3.55 kN; pose task 15.88 kg (-7.89 %), 3.38 kN; position task 2.70 kg (-84.34 %), 1.17 kN
// (-67.04 %). The target's position is ours (scenarios/zhang7dof.yaml says why).
TEST(AnalyzeCapture, ReproducesZhangTable7OnTheReconstructed7Dof) {
  const auto run = [](const std::string& scenario) {
    // --true-target: the paper plans with the true target (the scenarios' 20 % estimate offset
    // is for the detumble phase that follows).
    const CliRun r = analyze("capture --scenario " + kScenarios + scenario + ".yaml --true-target --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const nlohmann::json position = run("zhang7dof"), pose = run("zhang7dof-pose"), baseline = run("zhang7dof-baseline");
  const double paper_baseline[7] = {-0.81, 90.80, 68.96, -47.37, 67.83, 91.01, -0.92};
  const double paper_position[7] = {43.84, 127.47, 69.31, -22.02, 121.81, 86.01, 0.0};
  for (const nlohmann::json* j : {&position, &pose, &baseline}) {
    EXPECT_EQ((*j)["baseline_task"], "pose");
    EXPECT_DOUBLE_EQ((*j)["target_mass_kg"].get<double>(), 200.0);
    const nlohmann::json& b = (*j)["baseline"];
    EXPECT_EQ(b["status"], "ok");
    EXPECT_LT(b["final_ee_error_m"].get<double>(), 1e-4);
    for (int i = 0; i < 7; ++i)
      EXPECT_NEAR(b["final_joints_deg"][i].get<double>(), paper_baseline[i], 2.0) << "baseline joint " << i + 1;
    EXPECT_NEAR(b["iem_kg"].get<double>(), 17.24, 0.03 * 17.24);
    EXPECT_NEAR(b["fmax_n"].get<double>(), 3550.0, 0.03 * 3550.0);
  }
  // The same baseline in all three (the same path, the same pose task, gain 0).
  EXPECT_DOUBLE_EQ(position["baseline"]["iem_kg"].get<double>(), baseline["baseline"]["iem_kg"].get<double>());
  EXPECT_DOUBLE_EQ(pose["baseline"]["iem_kg"].get<double>(), baseline["baseline"]["iem_kg"].get<double>());
  EXPECT_EQ(position["task"], "position");
  EXPECT_EQ(position["redundancy"], 4);
  EXPECT_EQ(pose["redundancy"], 1);
  EXPECT_GE(position["iem_reduction"].get<double>(), 0.80);   // paper 84.34 %
  EXPECT_GE(position["fmax_reduction"].get<double>(), 0.60);  // paper 67.04 %
  EXPECT_NEAR(position["optimized"]["iem_kg"].get<double>(), 2.70, 0.03 * 2.70);
  for (int i = 0; i < 7; ++i)
    EXPECT_NEAR(position["optimized"]["final_joints_deg"][i].get<double>(), paper_position[i], 6.0)
        << "position task joint " << i + 1;
  EXPECT_NEAR(pose["iem_reduction"].get<double>(), 0.0789, 0.03);  // within 3 points of the paper
  EXPECT_NEAR(pose["fmax_reduction"].get<double>(), 0.0479, 0.03);
  EXPECT_LT(pose["optimized"]["final_ee_angle_error_deg"].get<double>(), 1e-3);
  std::printf("Table 7: baseline %.3f kg %.0f N; pose %.3f kg (%.2f %%); position %.3f kg (%.2f %%), %.0f N (%.2f %%)\n",
              baseline["baseline"]["iem_kg"].get<double>(), baseline["baseline"]["fmax_n"].get<double>(),
              pose["optimized"]["iem_kg"].get<double>(), 100 * pose["iem_reduction"].get<double>(),
              position["optimized"]["iem_kg"].get<double>(), 100 * position["iem_reduction"].get<double>(),
              position["optimized"]["fmax_n"].get<double>(), 100 * position["fmax_reduction"].get<double>());
}

TEST(AnalyzeCapture, BaselineTaskFlagAndKey) {
  // --baseline-task overrides the scenario's capture.baseline_task; without either the
  // baseline runs the capture task itself.
  const CliRun r = analyze("capture --scenario " + kScenarios + "zhang7dof.yaml --baseline-task position --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["baseline_task"], "position");
  EXPECT_LT(j["iem_reduction"].get<double>(), 0.80);  // against the position-task pseudo-inverse
  const CliRun z = analyze("capture --scenario " + kScenarios + "zhang3dof.yaml --json");
  ASSERT_EQ(z.exit_code, 0) << z.err;
  EXPECT_EQ(nlohmann::json::parse(z.out)["baseline_task"], "position");
  EXPECT_NE(analyze("capture --scenario " + kScenarios + "zhang7dof.yaml --baseline-task sideways").exit_code, 0);
  // Without --true-target the planner plans with the estimate (offset 0.2: 240 kg).
  EXPECT_DOUBLE_EQ(j["target_mass_kg"].get<double>(), 240.0);
}

TEST(AnalyzeCapture, GainZeroGivesNoReduction) {
  const CliRun r = analyze("capture --scenario " + kScenarios + "zhang3dof.yaml --gain 0 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["iem_reduction"].get<double>(), 0.0);
}

// The force-limited approach (issue 15): --max-force N gives the approach speed whose predicted
// peak is N (half the unconstrained prediction here), keeps every key, and overrides the
// scenario's capture.max_contact_force_n; the scenario name may come without --scenario.
TEST(AnalyzeCapture, MaxForceGivesTheApproachSpeedForTheLimit) {
  const CliRun u = analyze("capture " + kScenarios + "zhang3dof.yaml --json");
  ASSERT_EQ(u.exit_code, 0) << u.err;
  const nlohmann::json free = nlohmann::json::parse(u.out);
  EXPECT_DOUBLE_EQ(free["approach_speed_m_s"].get<double>(), 0.2);
  EXPECT_TRUE(free["max_contact_force_n"].is_null());
  EXPECT_FALSE(free["force_limited"].get<bool>());
  EXPECT_DOUBLE_EQ(free["predicted_fmax_n"].get<double>(), free["optimized"]["fmax_n"].get<double>());
  const double limit = 0.5 * free["predicted_fmax_n"].get<double>();
  char flag[64];
  std::snprintf(flag, sizeof flag, " --max-force %.17g", limit);
  // In the scenario a limit far too high (the speed would stay at its bound 0.2): the flag wins.
  char dir[] = "/tmp/grapple_analyze_force_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string sc = grapple::test_support::writeScenarioWithKey(kScenarios + "zhang3dof.yaml", dir, "capture",
                                                                     "max_contact_force_n: 1.0e6");
  for (const std::string& file : {kScenarios + "zhang3dof.yaml", sc}) {
    const CliRun r = analyze("capture --scenario " + file + flag + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_EQ(r.out.find('\n'), r.out.size() - 1) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (const auto& [key, value] : free.items()) EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_DOUBLE_EQ(j["max_contact_force_n"].get<double>(), limit);
    EXPECT_TRUE(j["force_limited"].get<bool>());
    EXPECT_LT(j["approach_speed_m_s"].get<double>(), 0.2);
    EXPECT_LE(j["predicted_fmax_n"].get<double>(), limit);
    EXPECT_NEAR(j["predicted_fmax_n"].get<double>() / limit, 1.0, 1e-6);
    EXPECT_DOUBLE_EQ(j["predicted_fmax_n"].get<double>(), j["optimized"]["fmax_n"].get<double>());
    EXPECT_NEAR(j["predicted_contact_velocity_m_s"].get<double>() / j["approach_speed_m_s"].get<double>(), 1.0, 1e-3);
  }
  // The key alone: its limit, bounded by the file's approach speed 0.2.
  const CliRun k = analyze("capture " + sc + " --json");
  ASSERT_EQ(k.exit_code, 0) << k.err;
  const nlohmann::json kj = nlohmann::json::parse(k.out);
  EXPECT_DOUBLE_EQ(kj["max_contact_force_n"].get<double>(), 1.0e6);
  EXPECT_FALSE(kj["force_limited"].get<bool>());
  EXPECT_DOUBLE_EQ(kj["approach_speed_m_s"].get<double>(), 0.2);
  std::filesystem::remove_all(dir);
}

TEST(AnalyzeCapture, MaxForceMustBePositive) {
  for (const char* v : {"0", "-100", "nan"}) {
    const CliRun r = analyze("capture --scenario " + kScenarios + "zhang3dof.yaml --max-force " + v + " --json");
    EXPECT_NE(r.exit_code, 0) << v;
    EXPECT_NE(r.err.find("--max-force"), std::string::npos) << v << ": " << r.err;
  }
}

TEST(AnalyzeCapture, BadFlags) {
  EXPECT_NE(analyze("capture --scenario " + kScenarios + "zhang3dof.yaml --task sideways").exit_code, 0);
  const CliRun neg = analyze("capture --scenario " + kScenarios + "zhang3dof.yaml --gain -1");
  EXPECT_NE(neg.exit_code, 0);
  EXPECT_NE(neg.err.find("--gain"), std::string::npos) << neg.err;
  const CliRun missing = analyze("capture --scenario /nonexistent.yaml");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("nonexistent"), std::string::npos) << missing.err;
}

}  // namespace

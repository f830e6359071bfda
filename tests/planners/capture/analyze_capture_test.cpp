// grapple-analyze capture, run as a binary: one JSON object with the documented keys, the
// zhang3dof acceptance numbers (capture.md §5), and flag errors.
#include <gtest/gtest.h>

#include "grapple/test_support/run_command.hpp"

#include <cstdio>
#include <cstdlib>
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

TEST(AnalyzeCapture, GainZeroGivesNoReduction) {
  const CliRun r = analyze("capture --scenario " + kScenarios + "zhang3dof.yaml --gain 0 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["iem_reduction"].get<double>(), 0.0);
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

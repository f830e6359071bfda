// grapple-analyze capture, run as a binary: one JSON object with the documented keys, the
// zhang3dof acceptance numbers (capture.md §5), and flag errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace {

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CliRun analyze(const std::string& args) {
  const std::string tag = "/tmp/grapple_analyze_capture_test_" + std::to_string(::getpid());
  const std::string cmd = std::string(GRAPPLE_BIN_DIR) + "/grapple-analyze " + args + " >" + tag + ".out 2>" + tag + ".err";
  CliRun r;
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(tag + ".out");
  r.err = slurp(tag + ".err");
  std::remove((tag + ".out").c_str());
  std::remove((tag + ".err").c_str());
  return r;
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

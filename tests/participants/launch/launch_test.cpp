// grapple-launch as a process: flag errors, a participant that fails, and Ctrl-C. (The whole
// mission to STABILIZED needs grapple-controller: launch_mission_test.cpp when it is built.)
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "grapple/test_support/child_process.hpp"
#include "grapple/test_support/run_command.hpp"
#include "grapple/test_support/test_ids.hpp"
#include "launch.hpp"

namespace {

const std::string kBin = GRAPPLE_BIN_DIR;
const std::string kScenario = std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/wang7dof-20.yaml";
using namespace std::chrono_literals;

std::string domainFor(const std::string& test) {
  return std::to_string(grapple::test_support::testDomain(test, 10, 200));
}

nlohmann::json lastJson(const std::string& out) {
  const std::size_t b = out.rfind("\n{");
  return nlohmann::json::parse(b == std::string::npos ? out : out.substr(b + 1));
}

}  // namespace

TEST(LaunchFlags, BadInputNamesIt) {
  struct Case {
    std::string args, names;
  };
  for (const Case& c : {Case{"", "scenario"}, Case{"/nonexistent.yaml", "/nonexistent.yaml"},
                        Case{kScenario + " --dds rti", "rti"},
                        Case{kScenario + " --dds-of plant=rti", "rti"},
                        Case{kScenario + " --dds-of rover=fastdds", "rover"},
                        Case{kScenario + " --dds-of plant", "plant"},
                        Case{kScenario + " --without plant", "plant"},
                        Case{kScenario + " --realtime -1", "--realtime"}}) {
    const auto r = grapple::test_support::runCommand(kBin + "/grapple-launch " + c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << c.args << ": " << r.err;
  }
}

TEST(LaunchFlags, ParseDdsOf) {
  const auto m = grapple::launch::parseDdsOf("plant=fastdds,logger=cyclonedds");
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m.at("plant"), "fastdds");
  EXPECT_EQ(m.at("logger"), "cyclonedds");
  EXPECT_THROW(grapple::launch::parseDdsOf("plant=fastdds,"), std::invalid_argument);
}

TEST(LaunchSupervision, AFailingParticipantAbortsTheRunWithItsReason) {
  // Without a controller the lockstep plant gives up after its --wait-s (10 s): the run is
  // ABORTED, the summary names the plant's error, the exit code is 1, nothing is left running.
  const std::string run_id = grapple::test_support::testRunId("fail", "launch-test-");
  const auto r = grapple::test_support::runCommand(
      kBin + "/grapple-launch " + kScenario + " --without controller,logger --json --domain " +
      domainFor("fail") + " --run-id " + run_id);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json j = lastJson(r.out);
  EXPECT_EQ(j["outcome"], "ABORTED");
  EXPECT_NE(j["reason"].get<std::string>().find("plant exited with code 1"), std::string::npos) << j.dump();
  EXPECT_NE(j["reason"].get<std::string>().find("actuator_command"), std::string::npos) << j.dump();
  EXPECT_EQ(j["dds"]["plant"], "cyclonedds");
  EXPECT_FALSE(j["dds"].contains("controller"));
  for (const char* key : {"scenario", "outcome", "dds", "sim_time_s", "wall_time_s", "steps", "capture_time_s",
                          "predicted_iem_kg", "predicted_fmax_n", "measured_fmax_n", "contact_duration_s",
                          "detumble_T_s", "detumble_time_s", "max_abs_ee_torque_nm", "max_base_rate_rad_s",
                          "max_ee_pos_err_m", "max_ee_att_err", "final_target_rate_rad_s", "log",
                          "samples_logged", "samples_lost", "state_digest"})
    EXPECT_TRUE(j.contains(key)) << key;
  // No logger, no log: the launcher measures the states from the log only, so it reports none
  // (null, never a 0 that would read as a bound met).
  for (const char* key : {"max_abs_ee_torque_nm", "latch_peak_ee_torque_nm", "max_base_rate_rad_s",
                          "max_base_rate_settled_rad_s", "max_ee_pos_err_m", "max_ee_att_err",
                          "final_target_rate_rad_s", "states_measured"})
    EXPECT_TRUE(j[key].is_null()) << key << ": " << j[key].dump();
  // The others were stopped by the launcher, cleanly.
  EXPECT_EQ(j["exit_codes"]["detumbler"], 0);
  EXPECT_EQ(j["exit_codes"]["capture-planner"], 0);
}

TEST(LaunchSupervision, CtrlCTearsEverythingDownAndPrintsTheSummary) {
  const std::string run_id = grapple::test_support::testRunId("int", "launch-test-");
  grapple::test_support::ChildProcess launch(
      {kBin + "/grapple-launch", kScenario, "--without", "controller,logger", "--json", "--domain",
       domainFor("int"), "--run-id", run_id},
      {.stdout_path = "/tmp/grapple_launch_test_int.out", .stderr_path = "/tmp/grapple_launch_test_int.err",
       .env = {}, .unset_env = {}});
  ASSERT_TRUE(launch.started());
  std::this_thread::sleep_for(2s);
  const auto t0 = std::chrono::steady_clock::now();
  kill(launch.pid(), SIGINT);
  const int rc = launch.waitOrKill(20s);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 8.0);
  EXPECT_EQ(rc, 130) << launch.err();
  const nlohmann::json j = lastJson(launch.out());
  EXPECT_EQ(j["outcome"], "ABORTED");
  EXPECT_EQ(j["reason"], "interrupted");
  for (const char* p : {"plant", "detumbler", "capture-planner"}) EXPECT_NE(j["exit_codes"][p], 137) << p;  // none killed
}

// The whole mission through grapple-launch (the README's main job), wang7dof-20 in lockstep:
// STABILIZED, the summary's keys and the paper's bounds, a complete log, and the same plant
// digest with every participant on Cyclone DDS and with the plant and logger on Fast DDS.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "grapple/test_support/run_command.hpp"
#include "grapple/test_support/test_ids.hpp"

namespace {

const std::string kBin = GRAPPLE_BIN_DIR;
const std::string kScenario = std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/wang7dof-20.yaml";

struct Launched {
  int rc = -1;
  nlohmann::json summary;
  std::string err, log;
};

Launched launch(const std::string& tag, const std::string& extra) {
  Launched l;
  l.log = "/tmp/grapple_launch_mission_" + std::to_string(getpid()) + "_" + tag + ".sqlite";
  std::remove(l.log.c_str());
  const auto r = grapple::test_support::runCommand(
      kBin + "/grapple-launch " + kScenario + " --json --log " + l.log + " --domain " +
      std::to_string(grapple::test_support::testDomain("mission" + tag, 10, 200)) + " --run-id " +
      grapple::test_support::testRunId(tag, "launch-mission-") + " " + extra);
  l.rc = r.exit_code;
  l.err = r.err;
  const std::size_t b = r.out.rfind("\n{");
  if (!r.out.empty()) l.summary = nlohmann::json::parse(b == std::string::npos ? r.out : r.out.substr(b + 1), nullptr, false);
  return l;
}

long long sqliteCount(const std::string& db, const std::string& topic) {
  const auto r = grapple::test_support::runCommand("sqlite3 " + db + " \"select count(*) from samples where topic = '" +
                                                   topic + "'\"");
  return r.exit_code == 0 ? std::atoll(r.out.c_str()) : -1;
}

}  // namespace

TEST(LaunchMission, Wang7dof20IsStabilizedAndTheLogIsComplete) {
  const Launched a = launch("cyc", "--dds cyclonedds");
  ASSERT_EQ(a.rc, 0) << a.summary.dump() << "\n" << a.err;
  const nlohmann::json& s = a.summary;
  std::printf("[grapple-launch wang7dof-20, all cyclonedds] %s\n", s.dump().c_str());
  EXPECT_EQ(s["outcome"], "STABILIZED");
  for (const char* key : {"scenario", "outcome", "dds", "sim_time_s", "wall_time_s", "steps", "capture_time_s",
                          "predicted_iem_kg", "predicted_fmax_n", "measured_fmax_n", "contact_duration_s",
                          "detumble_T_s", "detumble_time_s", "max_abs_ee_torque_nm", "max_base_rate_rad_s",
                          "max_ee_pos_err_m", "max_ee_att_err", "final_target_rate_rad_s", "log",
                          "samples_logged", "samples_lost", "state_digest"})
    ASSERT_TRUE(s.contains(key) && !s[key].is_null()) << key << ": " << s.dump();
  for (const char* p : {"plant", "capture-planner", "detumbler", "controller", "logger"}) {
    EXPECT_EQ(s["dds"][p], "cyclonedds") << p;
    EXPECT_EQ(s["exit_codes"][p], 0) << p;
  }
  // The run ended on the controller's END command: one state after STABILIZED.
  EXPECT_NEAR(s["sim_time_s"].get<double>(), s["capture_time_s"].get<double>() + s["detumble_time_s"].get<double>(),
              0.02);
  EXPECT_EQ(s["steps"].get<long long>(), std::llround(s["sim_time_s"].get<double>() * 100) + 1);
  // The paper's bounds (detumble.md §5) with the tolerances of the controller's own test
  // (docs/controller.md: the plant's latch disturbs the first steps of the path).
  EXPECT_LT(s["max_ee_pos_err_m"].get<double>(), 2 * 2e-3);
  EXPECT_LT(s["max_ee_att_err"].get<double>(), 2 * 1e-3);
  EXPECT_LT(s["final_target_rate_rad_s"].get<double>(), 1e-3);
  EXPECT_GT(s["measured_fmax_n"].get<double>(), 0.0);
  // Every sample of the run is in the log, none lost.
  EXPECT_EQ(s["samples_lost"], 0);
  const long long steps = s["steps"].get<long long>();
  for (const char* topic : {"grapple/robot_state", "grapple/target_state", "grapple/clock"})
    EXPECT_EQ(sqliteCount(a.log, topic), steps) << topic;
  EXPECT_EQ(sqliteCount(a.log, "grapple/actuator_command"), steps - 1);
  EXPECT_EQ(sqliteCount(a.log, "grapple/capture_event"), 1);

  // Mixed vendors: the same commands, so the same states, so the same digest.
  const Launched b = launch("mix", "--dds cyclonedds --dds-of plant=fastdds,logger=fastdds");
  ASSERT_EQ(b.rc, 0) << b.summary.dump() << "\n" << b.err;
  EXPECT_EQ(b.summary["dds"]["plant"], "fastdds");
  EXPECT_EQ(b.summary["state_digest"], s["state_digest"]);
  EXPECT_EQ(b.summary["steps"], s["steps"]);
  EXPECT_EQ(b.summary["samples_lost"], 0);
  std::remove(a.log.c_str());
  std::remove(b.log.c_str());
}

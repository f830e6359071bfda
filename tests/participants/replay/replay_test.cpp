// grapple-replay (issue 15, docs/replay.md): a mission log replayed at full speed onto another
// domain and run id and logged again gives the same samples (topic, writer, step, time, seq,
// payload) and so the same state digest; the logged timing is kept when a rate is given; bad
// input gives its message. One wang7dof-20 mission (~3 s wall) is shared by the suite's cases.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "grapple/test_support/cli_output.hpp"
#include "grapple/test_support/run_command.hpp"
#include "grapple/test_support/test_ids.hpp"

namespace {

namespace fs = std::filesystem;
using grapple::test_support::runCommand;
using nlohmann::json;

const std::string kBin = GRAPPLE_BIN_DIR;

fs::path tmpDir() {
  static const fs::path d = grapple::test_support::processTempDir("grapple_replay_test");
  return d;
}

json lastJson(const std::string& out) { return grapple::test_support::lastJsonObject(out); }

std::string rows(const std::string& db, const std::string& where = "") {
  const auto r = runCommand("sqlite3 " + db + " \"select topic, writer_id, step, sim_time_s, seq, payload from samples " +
                            where + " order by topic, id\"");
  return r.exit_code == 0 ? r.out : "error: " + r.err;
}

class Replay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    log_ = new std::string((tmpDir() / "mission.sqlite").string());
    const auto r = runCommand(kBin + "/grapple-launch " + std::string(GRAPPLE_SOURCE_DIR) +
                              "/scenarios/wang7dof-20.yaml --json --log " + *log_ + " --domain " +
                              std::to_string(grapple::test_support::testDomain("replaymission", 10, 200)) +
                              " --run-id " + grapple::test_support::testRunId("mission", "replay-"));
    summary_ = new json(lastJson(r.out));
  }
  static void TearDownTestSuite() {
    delete log_;
    delete summary_;
  }
  // Logs `tag`'s replay of the mission log with `flags` into a new log; returns (replay JSON, log).
  static std::pair<json, std::string> relog(const std::string& tag, const std::string& flags) {
    const std::string out = (tmpDir() / (tag + ".sqlite")).string();
    const std::string domain = std::to_string(grapple::test_support::testDomain("replay" + tag, 10, 200));
    const std::string run_id = grapple::test_support::testRunId(tag, "relog-");
    // The logger ends 3 s after the last sample; the replay waits for it on every topic.
    const std::string cmd = "(" + kBin + "/grapple-logger --domain " + domain + " --run-id " + run_id + " --log " + out +
                            " --scenario " + std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/wang7dof-20.yaml --timeout 3 > /dev/null 2>&1 &) ; " + kBin + "/grapple-replay " + *log_ + " --domain " +
                            domain + " --run-id " + run_id + " --wait-readers 1 " + flags +
                            " && for i in $(seq 100); do sqlite3 " + out +
                            " 'select clean_shutdown from run' 2>/dev/null | grep -q 1 && break; sleep 0.1; done";
    const auto r = runCommand("{ " + cmd + "; }");  // runCommand redirects the whole group
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return {lastJson(r.out), out};
  }
  static std::string* log_;
  static json* summary_;
};
std::string* Replay::log_ = nullptr;
json* Replay::summary_ = nullptr;

TEST_F(Replay, AtFullSpeedLoggedAgainGivesTheSameSamplesAndDigest) {
  ASSERT_EQ(summary_->value("outcome", ""), "STABILIZED");
  const auto [replayed, relogged] = relog("full", "--rate 0");
  ASSERT_TRUE(replayed.is_object());
  EXPECT_EQ(replayed["acknowledged"], true);
  EXPECT_GT(replayed["samples_written"].get<long long>(), 5000);
  // The states went out as the plant sent them: one step_state per logged step (the relogged
  // rows below come from it), and nothing on robot_state, which no one read.
  const auto steps = runCommand("sqlite3 " + *log_ + " 'select count(*) from robot_state'");
  ASSERT_EQ(steps.exit_code, 0) << steps.err;
  EXPECT_EQ(std::to_string(replayed["per_topic"].value("grapple/step_state", -1LL)) + "\n", steps.out);
  EXPECT_FALSE(replayed["per_topic"].contains("grapple/robot_state")) << replayed.dump();
  const std::string a = rows(*log_), b = rows(relogged);
  ASSERT_EQ(a.rfind("error", 0), std::string::npos) << a;
  EXPECT_GT(a.size(), 1000000u);
  EXPECT_TRUE(a == b) << "the relogged samples differ (" << a.size() << " vs " << b.size() << " bytes)";
  // The plant's digest, recomputed from the relogged states, is the original run's.
  const auto rep = runCommand(kBin + "/grapple-analyze report " + relogged + " --out " + (tmpDir() / "rep").string() +
                              " --json");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  EXPECT_EQ(lastJson(rep.out)["run"]["state_digest_of_log"], (*summary_)["state_digest"]);
}

TEST_F(Replay, KeepsTheLoggedTimingScaledByTheRate) {
  // Plans and events only (a few dozen samples over the 0.4-2.5 s the mission took: ~0.45 s on a
  // quiet machine since the CPU placement of session 12, more under load): at --rate 4 the replay
  // takes at least a quarter of the logged span (a lower bound: no timing upper bound on a shared
  // machine). The span only has to be long enough for the scaling to show against the ms timing.
  const auto [replayed, relogged] =
      relog("rate", "--rate 4 --topics capture_plan,detumble_plan,contact_event,capture_event,mission_status");
  ASSERT_TRUE(replayed.is_object());
  const double span = replayed["logged_span_s"].get<double>();
  EXPECT_GT(span, 0.2);
  EXPECT_GE(replayed["wall_time_s"].get<double>(), span / 4 - 1e-3);
  const std::string where =
      "where topic in ('grapple/capture_plan','grapple/detumble_plan','grapple/contact_event',"
      "'grapple/capture_event','grapple/mission_status')";
  EXPECT_EQ(rows(*log_, where), rows(relogged, where));
  EXPECT_EQ(rows(relogged, "where topic = 'grapple/robot_state'"), "");
}

TEST(ReplayErrors, ABadLogOrTopicIsNamed) {
  auto r = runCommand(kBin + "/grapple-replay /nonexistent/x.sqlite --domain 3");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("grapple-replay: error: log /nonexistent/x.sqlite: no such file"), std::string::npos) << r.err;
  const std::string other = (tmpDir() / "other.sqlite").string();
  ASSERT_EQ(runCommand("sqlite3 " + other + " 'create table x(a)'").exit_code, 0);
  r = runCommand(kBin + "/grapple-replay " + other + " --domain 3");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not a grapple log"), std::string::npos) << r.err;
  r = runCommand(kBin + "/grapple-replay x.sqlite --rate -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--rate"), std::string::npos) << r.err;
}

}  // namespace

// grapple-analyze mission (issue 17): the mission in one process without DDS, as a user runs it.
// Its agreement with grapple-launch (digest and figures, every shipped scenario) is checked
// beside each launched mission (tests/participants/launch/launch_mission_test.cpp); here: its
// own contract (one JSON object on stdout, the exit code of the outcome, errors that name their
// input) and that a run is reproducible.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "grapple/test_support/run_command.hpp"

namespace {

using grapple::test_support::runCommand;
using nlohmann::json;

const std::string kBin = GRAPPLE_BIN_DIR;
const std::string kScenario = std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/wang7dof-20.yaml";

}  // namespace

// Cut short before the capture: no terminal phase, so TIMEOUT and exit 1, as grapple-launch
// ends such a run; the summary is still printed whole, and twice the same run gives the same
// digest to the bit.
TEST(AnalyzeMission, ARunCutShortIsTimeoutExitOneAndReproducible) {
  std::string digest;
  for (int i = 0; i < 2; ++i) {
    const auto r = runCommand(kBin + "/grapple-analyze mission " + kScenario + " --json --end-time 3");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    const json j = json::parse(r.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << "stdout holds the summary alone:\n" << r.out;
    EXPECT_EQ(j["outcome"], "TIMEOUT") << j.dump();
    EXPECT_EQ(j["steps"], 301) << "steps 0..300 at 100 Hz";
    EXPECT_NEAR(j["sim_time_s"].get<double>(), 3.0, 1e-9);
    EXPECT_EQ(j["plans"]["capture"], 1) << j.dump();
    EXPECT_TRUE(j["capture_time_s"].is_null()) << "no capture before 3 s";
    EXPECT_NE(r.err.find("grapple-capture-planner: plan 1"), std::string::npos) << "progress lines on stderr:\n" << r.err;
    ASSERT_EQ(j["state_digest"].get<std::string>().size(), 16u);
    if (i == 0) digest = j["state_digest"];
    else EXPECT_EQ(j["state_digest"], digest) << "the same run twice";
  }
}

// Without --json: one "key value" line per summary key, the progress lines among them.
TEST(AnalyzeMission, TextSummaryHasOneLinePerKey) {
  const auto r = runCommand(kBin + "/grapple-analyze mission " + kScenario + " --end-time 0.5");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  for (const char* line : {"\noutcome                  TIMEOUT\n", "\nmode                     in-process\n",
                           "\nstate_digest             "})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
}

// Every input a user can get wrong gives one line naming it, and nothing runs.
TEST(AnalyzeMission, BadInputNamesIt) {
  struct Case {
    std::string args, names;
  };
  for (const Case& c : {Case{"", "scenario"}, Case{"/nonexistent.yaml", "/nonexistent.yaml"},
                        Case{kScenario + " --end-time -1", "--end-time"}, Case{kScenario + " --end-after x", "--end-after"},
                        Case{kScenario + " --bogus", "--bogus"}}) {
    const auto r = runCommand(kBin + "/grapple-analyze mission " + c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(r.out.find("grapple-capture-planner"), std::string::npos) << "nothing ran: " << r.out;
  }
}

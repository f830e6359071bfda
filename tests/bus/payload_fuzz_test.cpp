// Malformed samples from a peer (issue 14, item 4): grapple-test-payload-fuzzer writes mutated
// and random bytes, typed as every grapple topic, into a run; the run's readers on each vendor
// take them. grapple-logger reads every topic (the same bus readers and conversions every
// participant uses) and grapple-plant the commands (its command checks on top): neither may
// crash or hang, both end cleanly on their own terms, and the plant refuses the commands it
// cannot use and counts them. 2 x 6 s of fuzzing (the loaders' fuzz: tests/sim/scenario).
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "grapple/test_support/child_process.hpp"
#include "grapple/test_support/test_ids.hpp"

namespace {

namespace ts = grapple::test_support;
using namespace std::chrono_literals;
const std::string kBin = GRAPPLE_BIN_DIR;
const std::string kScenario = std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/wang7dof-20.yaml";

std::string lastLine(const std::string& out) {
  std::string s = out;
  while (!s.empty() && s.back() == '\n') s.pop_back();
  const std::size_t nl = s.rfind('\n');
  return nl == std::string::npos ? s : s.substr(nl + 1);
}

class PayloadFuzz : public ::testing::TestWithParam<std::string> {};

TEST_P(PayloadFuzz, ReadersOfEveryTopicSurviveMalformedSamples) {
  const std::string vendor = GetParam();
  const std::string tag = "payload_fuzz_" + vendor;
  const std::string domain = std::to_string(ts::testDomain(tag, 10, 200));
  const std::string run_id = ts::testRunId(tag, "fuzz-");
  const std::string dir = ::testing::TempDir() + "/" + tag + "_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string log = dir + "/fuzz.sqlite";
  std::filesystem::remove(log);
  ts::ChildProcess logger({kBin + "/grapple-logger", "--dds", vendor, "--domain", domain, "--run-id", run_id, "--log", log},
                          {.stdout_path = dir + "/logger.out", .stderr_path = dir + "/logger.err", .env = {}, .unset_env = {}});
  // Real time: the plant steps on whatever commands it accepts (none usable here) and ends at
  // its end time; its watchdog puts it in SAFE.
  ts::ChildProcess plant({kBin + "/grapple-plant", "--scenario", kScenario, "--dds", vendor, "--domain", domain, "--run-id",
                          run_id, "--realtime", "1", "--end-time", "8", "--wait-s", "20", "--json"},
                         {.stdout_path = dir + "/plant.out", .stderr_path = dir + "/plant.err", .env = {}, .unset_env = {}});
  std::this_thread::sleep_for(1s);
  ts::ChildProcess fuzzer({kBin + "/grapple-test-payload-fuzzer", "--domain", domain, "--run-id", run_id, "--seconds", "6",
                           "--seed", vendor == "fastdds" ? "2" : "1"},
                          {.stdout_path = dir + "/fuzzer.out", .stderr_path = dir + "/fuzzer.err", .env = {}, .unset_env = {}});
  ASSERT_EQ(fuzzer.waitOrKill(30s), 0) << fuzzer.err();
  std::printf("%s", fuzzer.out().c_str());
  EXPECT_NE(fuzzer.out().find("grapple/actuator_command: "), std::string::npos) << fuzzer.out();

  // The plant ran to its end time (it neither crashed nor hung) and refused what it could not use.
  ASSERT_EQ(plant.waitOrKill(30s), 0) << plant.err();
  const nlohmann::json p = nlohmann::json::parse(lastLine(plant.out()), nullptr, false);
  ASSERT_FALSE(p.is_discarded()) << plant.out();
  std::printf("plant: %s\n", p.dump().c_str());
  EXPECT_EQ(p["ended_by"], "end_time");
  EXPECT_GT(p["rejected_commands"].get<long long>(), 0) << "malformed commands that deserialized were refused";

  // The logger is alive and answers a Ctrl-C with its summary, having logged what deserialized.
  EXPECT_TRUE(logger.running()) << logger.err();
  logger.signal(SIGINT);
  ASSERT_EQ(logger.waitOrKill(20s), 0) << logger.err();
  const nlohmann::json l = nlohmann::json::parse(lastLine(logger.out()), nullptr, false);
  ASSERT_FALSE(l.is_discarded()) << logger.out();
  std::printf("logger: samples_logged %lld\n", l["samples_logged"].get<long long>());
  EXPECT_GT(l["samples_logged"].get<long long>(), 0);
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Vendors, PayloadFuzz, ::testing::Values("cyclonedds", "fastdds"),
                         [](const auto& param_info) { return param_info.param; });

}  // namespace

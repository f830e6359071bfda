// grapple-logger as a process against grapple-test-logger-publisher (samples.hpp): every sample
// in the file once, in order, with a payload that reads back (fromJsonAs) equal to what was
// sent; both vendors and a mixed pair; SIGTERM and SIGKILL mid-stream; seq gaps; a late logger
// and transient-local plans/events; --until-terminal; error paths. Each test has its own domain
// and run id (tests/support test_ids); every child dies with the test.
#include <gtest/gtest.h>

#include <signal.h>
#include <sqlite3.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "grapple/monitor/json.hpp"
#include "grapple/monitor/topic_table.hpp"
#include "grapple/test_support/child_process.hpp"
#include "grapple/test_support/run_command.hpp"
#include "grapple/test_support/test_ids.hpp"
#include "log_db.hpp"
#include "samples.hpp"

namespace {

namespace fs = std::filesystem;
namespace ts = grapple::test_support;
namespace mon = grapple::monitor;
using mon::Json;
using Child = ts::ChildProcess;

// A per-test temp folder for the log and the child outputs, removed when the test passed
// (kept for a look when it failed).
struct TempFolder {
  std::string path;
  ~TempFolder() {
    if (!::testing::Test::HasFailure()) fs::remove_all(path);
  }
};
struct Ids {
  int domain;
  std::string run;
  std::string dir;
  std::shared_ptr<TempFolder> folder;
};
Ids ids() {
  const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(t->test_suite_name()) + "." + t->name();
  Ids id{ts::testDomain(name, 20, 180), ts::testRunId(name, "log-"), "", nullptr};
  id.dir = (fs::path(::testing::TempDir()) / id.run).string();
  fs::remove_all(id.dir);
  fs::create_directories(id.dir);
  id.folder = std::make_shared<TempFolder>();  // no temporary: its destructor would remove the folder
  id.folder->path = id.dir;
  return id;
}

ts::ChildOptions logs(const Ids& id, const std::string& who) {
  return {.stdout_path = id.dir + "/" + who + ".out", .stderr_path = id.dir + "/" + who + ".err", .env = {},
          .unset_env = {"GRAPPLE_DDS"}};
}

std::vector<std::string> common(const Ids& id, const std::string& vendor) {
  return {"--dds", vendor, "--domain", std::to_string(id.domain), "--run-id", id.run};
}
std::vector<std::string> plus(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The last non-empty stdout line as JSON (the logger prints exactly one).
Json lastJsonLine(const std::string& out) {
  std::istringstream in(out);
  std::string line, last;
  int lines = 0;
  while (std::getline(in, line)) {
    if (!line.empty()) {
      last = line;
      ++lines;
    }
  }
  EXPECT_EQ(lines, 1) << out;
  return last.empty() ? Json() : Json::parse(last);
}

// Waits until the child's stderr has the logger's start line (its readers exist).
bool waitReady(const Child& c, std::chrono::seconds limit = std::chrono::seconds(20)) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (c.err().find("grapple-logger: logging") != std::string::npos) return true;
    if (!const_cast<Child&>(c).running()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

using grapple::logger_test::Db;
using grapple::logger_test::Row;

// The payload of `row` read back into the topic's struct equals the publisher's sample for its
// step (and the columns equal its header). Returns false (with a failure) otherwise.
bool payloadMatches(const std::string& topic, const Row& row, const std::string& writer = "test-pub") {
  return mon::visitTopic(mon::resolveTopic(topic), [&](const auto& t) {
    using T = typename std::decay_t<decltype(t)>::Message;
    const T sent = grapple::logger_test::makeSample<T>(static_cast<std::uint64_t>(row.step),
                                                       static_cast<std::uint64_t>(row.step), writer);
    const T back = mon::fromJsonAs<T>(Json::parse(row.payload), topic);
    EXPECT_EQ(back, sent) << topic << " step " << row.step << ": " << row.payload;
    EXPECT_EQ(row.seq, row.step);
    EXPECT_EQ(row.writer_id, writer);
    EXPECT_EQ(row.sim_time_s, sent.header.sim_time_s);
    return back == sent;
  });
}

// Rows of `topic` are steps first..first+n-1 in id order, each matching the sent sample.
void expectSteps(Db& db, const std::string& topic, std::int64_t first, std::int64_t n,
                 const std::string& writer = "test-pub") {
  SCOPED_TRACE(topic);
  const std::vector<Row> rows = db.rows(topic);
  ASSERT_EQ(static_cast<std::int64_t>(rows.size()), n);
  for (std::int64_t i = 0; i < n; ++i) {
    ASSERT_EQ(rows[i].step, first + i) << "row " << i;
    if (!payloadMatches(topic, rows[i], writer)) return;  // one failure is enough
  }
}

// --- every sample, in order, round trip ----------------------------------------------------------

struct Pair {
  const char* publisher;
  const char* logger;
};
class LoggerVendors : public ::testing::TestWithParam<Pair> {};

// States, commands and events at 100 Hz (60 rounds), plans at 10 Hz (5) from a second writer
// process: plans are keep-last 1, so a plan replaced in the writer's history before the reader
// acknowledged it is gone for good (seen at 100 Hz, Fast DDS -> Cyclone: the logger then counts
// it lost, as it should). Plans in a mission come seconds apart.
TEST_P(LoggerVendors, LogsEverySampleOnceInOrderWithPayloadsThatRoundTrip) {
  const Ids id = ids();
  const std::string log = id.dir + "/run.sqlite";
  constexpr int kN = 60, kPlans = 5;
  const std::vector<std::string> topics = {"grapple/clock",         "grapple/robot_state",   "grapple/target_state",
                                           "grapple/actuator_command", "grapple/contact_event", "grapple/contact_trace",
                                           "grapple/capture_event",    "grapple/mission_status"};
  const std::vector<std::string> plans = {"grapple/capture_plan", "grapple/detumble_plan"};
  // The clock, robot and target state go out as the plant sends them, in grapple/step_state.
  std::string topic_list = "grapple/step_state";
  for (const std::string& t : topics)
    if (t != "grapple/clock" && t != "grapple/robot_state" && t != "grapple/target_state") topic_list += "," + t;
  Child logger(ts::binPath("grapple-logger"),
               plus(common(id, GetParam().logger), {"--log", log, "--scenario", "scenarios/none.yaml"}),
               logs(id, "logger"));
  ASSERT_TRUE(waitReady(logger)) << logger.err();
  Child pub(ts::binPath("grapple-test-logger-publisher"),
            plus(common(id, GetParam().publisher), {"--topics", topic_list, "--count", std::to_string(kN), "--rate", "100"}),
            logs(id, "pub"));
  Child plan_pub(ts::binPath("grapple-test-logger-publisher"),
                 plus(common(id, GetParam().publisher), {"--topics", "capture_plan,detumble_plan", "--count",
                                                         std::to_string(kPlans), "--rate", "10", "--writer-id", "plan-pub"}),
                 logs(id, "plan_pub"));
  ASSERT_EQ(pub.waitOrKill(std::chrono::seconds(60)), 0) << pub.err();
  ASSERT_EQ(plan_pub.waitOrKill(std::chrono::seconds(60)), 0) << plan_pub.err();
  logger.terminate();
  ASSERT_EQ(logger.waitOrKill(std::chrono::seconds(20)), 0) << logger.err();

  const std::size_t total = kN * topics.size() + kPlans * plans.size();
  const Json j = lastJsonLine(logger.out());
  EXPECT_EQ(j.at("log"), log);
  EXPECT_EQ(j.at("samples_logged"), total);
  EXPECT_EQ(j.at("samples_lost"), 0);
  EXPECT_EQ(j.at("samples_missed_at_start"), 0);
  EXPECT_EQ(j.at("stop_reason"), "signal");
  Db db(log);
  EXPECT_EQ(db.scalar("PRAGMA integrity_check"), "ok");
  for (const std::string& t : topics) {
    EXPECT_EQ(j.at("topics").at(t).at("logged"), kN) << t;
    EXPECT_EQ(j.at("topics").at(t).at("lost"), 0) << t;
    EXPECT_EQ(j.at("topics").at(t).at("missed_at_start"), 0) << t;
    expectSteps(db, t, 0, kN);
  }
  for (const std::string& t : plans) {
    EXPECT_EQ(j.at("topics").at(t).at("logged"), kPlans) << t;
    expectSteps(db, t, 0, kPlans, "plan-pub");
  }
  EXPECT_EQ(db.scalar("SELECT run_id || '|' || vendor || '|' || domain || '|' || scenario || '|' || clean_shutdown || "
                      "'|' || samples_logged FROM run"),
            id.run + "|" + GetParam().logger + "|" + std::to_string(id.domain) + "|scenarios/none.yaml|1|" +
                std::to_string(total));
  EXPECT_EQ(db.scalar("SELECT count(*) FROM seq_gaps"), "0");
}

INSTANTIATE_TEST_SUITE_P(Pairs, LoggerVendors,
                         ::testing::Values(Pair{"cyclonedds", "cyclonedds"}, Pair{"fastdds", "fastdds"},
                                           Pair{"fastdds", "cyclonedds"}),
                         [](const ::testing::TestParamInfo<Pair>& p) {
                           return std::string(p.param.publisher) + "_to_" + p.param.logger;
                         });

// --- a 1 kHz state stream: nothing dropped ---------------------------------------------------------

// Clock, robot and target state (one step_state sample) and the command at 1 kHz for 3 s
// (4,000 logged samples/s): every one
// in the file, none lost. Records the logger's CPU time per wall second (not asserted: a shared
// machine's timing is no test; docs/logger.md has the bench).
TEST(LoggerProcess, KeepsUpWithAOneKilohertzStateStream) {
  const Ids id = ids();
  const std::string log = id.dir + "/fast.sqlite";
  constexpr int kN = 3000;
  Child logger(ts::binPath("grapple-logger"), plus(common(id, "cyclonedds"), {"--log", log}), logs(id, "logger"));
  ASSERT_TRUE(waitReady(logger)) << logger.err();
  Child pub(ts::binPath("grapple-test-logger-publisher"),
            plus(common(id, "cyclonedds"), {"--topics", "step_state,actuator_command", "--count",
                                            std::to_string(kN), "--rate", "1000"}),
            logs(id, "pub"));
  ASSERT_EQ(pub.waitOrKill(std::chrono::seconds(60)), 0) << pub.err();
  logger.terminate();
  ASSERT_EQ(logger.waitOrKill(std::chrono::seconds(20)), 0) << logger.err();
  const Json j = lastJsonLine(logger.out());
  EXPECT_EQ(j.at("samples_logged"), 4 * kN);
  EXPECT_EQ(j.at("samples_lost"), 0);
  Db db(log);
  for (const char* t : {"grapple/clock", "grapple/robot_state", "grapple/target_state", "grapple/actuator_command"}) {
    EXPECT_EQ(db.scalar(std::string("SELECT count(*) || ',' || min(step) || ',' || max(step) FROM samples WHERE topic = '") +
                        t + "'"),
              "3000,0,2999")
        << t;
  }
  // docs/logger.md's base-rate query, against the norm of the sample the publisher sent.
  const auto sent = grapple::logger_test::makeSample<grapple::msg::RobotState>(1234, 1234, "test-pub");
  const auto& w = sent.base_twist_I.angular_rad_s;
  const double expected = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const double got = std::stod(db.scalar(
      "SELECT printf('%.17g', sqrt(base_wx_rad_s * base_wx_rad_s + base_wy_rad_s * base_wy_rad_s + "
      "base_wz_rad_s * base_wz_rad_s)) AS base_rate_rad_s FROM robot_state WHERE step = 1234"));
  EXPECT_NEAR(got, expected, 1e-15 * expected);
  const double cpu = j.at("cpu_time_s").get<double>(), wall = j.at("wall_time_s").get<double>();
  RecordProperty("logger_cpu_s", std::to_string(cpu));
  RecordProperty("logger_wall_s", std::to_string(wall));
  std::printf("[ logger ] 4 kHz of samples for 3 s: logger CPU %.3f s over %.3f s wall (%.1f %% of one core)\n", cpu,
              wall, 100.0 * cpu / wall);
}

// --- stopping -------------------------------------------------------------------------------------

// SIGTERM while the publisher is still writing at 1 kHz: exit 0, the JSON line, a file that
// opens cleanly (checkpointed, clean_shutdown 1) and holds exactly the logged samples, which are
// the publisher's first M in order.
TEST(LoggerProcess, SigtermMidStreamFlushesAndClosesCleanly) {
  const Ids id = ids();
  const std::string log = id.dir + "/term.sqlite";
  Child logger(ts::binPath("grapple-logger"), plus(common(id, "fastdds"), {"--log", log, "--batch-rows", "200"}),
               logs(id, "logger"));
  ASSERT_TRUE(waitReady(logger)) << logger.err();
  Child pub(ts::binPath("grapple-test-logger-publisher"),
            plus(common(id, "cyclonedds"), {"--topics", "step_state", "--count", "0", "--rate", "1000"}),
            logs(id, "pub"));
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  ASSERT_TRUE(pub.running()) << pub.err();
  logger.terminate();
  ASSERT_EQ(logger.waitOrKill(std::chrono::seconds(20)), 0) << logger.err();
  const Json j = lastJsonLine(logger.out());
  EXPECT_EQ(j.at("stop_reason"), "signal");
  EXPECT_EQ(j.at("samples_lost"), 0);
  EXPECT_FALSE(fs::exists(log + "-wal")) << "not checkpointed at close";
  Db db(log);
  EXPECT_EQ(db.scalar("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(db.scalar("SELECT clean_shutdown || ',' || stop_reason FROM run"), "1,signal");
  for (const char* t : {"grapple/clock", "grapple/robot_state", "grapple/target_state"}) {
    const std::int64_t logged = j.at("topics").at(t).at("logged").get<std::int64_t>();
    EXPECT_GT(logged, 200) << t;  // more than a batch: the publisher ran ~2 s
    expectSteps(db, t, 0, logged);
  }
}

// SIGKILL (a crash): the file still opens, holds a gap-free prefix of what was sent, and says
// it was not closed cleanly. The bound itself (at most one open batch) is LogStore's test.
TEST(LoggerProcess, SigkillLeavesAReadablePrefix) {
  const Ids id = ids();
  const std::string log = id.dir + "/kill.sqlite";
  Child logger(ts::binPath("grapple-logger"), plus(common(id, "cyclonedds"), {"--log", log}), logs(id, "logger"));
  ASSERT_TRUE(waitReady(logger)) << logger.err();
  Child pub(ts::binPath("grapple-test-logger-publisher"),
            plus(common(id, "cyclonedds"), {"--topics", "step_state", "--count", "0", "--rate", "1000"}),
            logs(id, "pub"));
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  logger.signal(SIGKILL);
  logger.waitOrKill(std::chrono::seconds(5));
  EXPECT_TRUE(logger.out().empty()) << logger.out();
  Db db(log);
  EXPECT_EQ(db.scalar("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(db.scalar("SELECT clean_shutdown FROM run"), "0");
  const std::int64_t n = std::stoll(db.scalar("SELECT count(*) FROM samples WHERE topic = 'grapple/robot_state'"));
  EXPECT_GT(n, 100);
  expectSteps(db, "grapple/robot_state", 0, n);
}

// --- samples_lost -----------------------------------------------------------------------------------

TEST(LoggerProcess, CountsSeqGapsAsLost) {
  const Ids id = ids();
  const std::string log = id.dir + "/gap.sqlite";
  Child logger(ts::binPath("grapple-logger"),
               plus(common(id, "cyclonedds"), {"--log", log, "--topics", "robot_state,grapple/mission_status"}),
               logs(id, "logger"));
  ASSERT_TRUE(waitReady(logger)) << logger.err();
  Child pub(ts::binPath("grapple-test-logger-publisher"),
            plus(common(id, "fastdds"),
                 {"--topics", "robot_state,mission_status,clock", "--count", "30", "--rate", "200", "--gap-at", "10",
                  "--no-wait", "clock"}),
            logs(id, "pub"));
  ASSERT_EQ(pub.waitOrKill(std::chrono::seconds(60)), 0) << pub.err();
  logger.terminate();
  ASSERT_EQ(logger.waitOrKill(std::chrono::seconds(20)), 0) << logger.err();
  const Json j = lastJsonLine(logger.out());
  EXPECT_EQ(j.at("samples_lost"), 2);
  EXPECT_EQ(j.at("samples_logged"), 58);
  Db db(log);
  for (const char* t : {"grapple/robot_state", "grapple/mission_status"}) {
    EXPECT_EQ(j.at("topics").at(t).at("lost"), 1) << t;
    EXPECT_EQ(j.at("topics").at(t).at("gaps"), 1) << t;
    EXPECT_EQ(db.scalar(std::string("SELECT after_seq || ',' || next_seq || ',' || lost FROM seq_gaps WHERE topic = '") +
                        t + "'"),
              "9,11,1");
    const std::vector<Row> rows = db.rows(t);
    ASSERT_EQ(rows.size(), 29u);
    EXPECT_EQ(rows[9].step, 9);
    EXPECT_EQ(rows[10].step, 11);
  }
  EXPECT_EQ(db.scalar("SELECT samples_lost FROM run"), "2");
  // --topics: the clock the publisher also wrote is not subscribed, so not logged.
  EXPECT_FALSE(j.at("topics").contains("grapple/clock")) << j.dump();
  EXPECT_EQ(db.scalar("SELECT count(*) FROM samples WHERE topic = 'grapple/clock'"), "0");
  EXPECT_EQ(db.scalar("SELECT topics FROM run"), "grapple/robot_state,grapple/mission_status");
  EXPECT_EQ(db.scalar("SELECT sum(lost) FROM topic_stats"), "2");
}

// --- a late logger --------------------------------------------------------------------------------

// Plans and events are written before the logger exists; the logger, started late, gets the
// transient-local history (plans keep-last 1: the last; events keep-last 256: all five), then
// the terminal status ends it on its own (--until-terminal).
class LateLogger : public ::testing::TestWithParam<Pair> {};
TEST_P(LateLogger, GetsTransientLocalPlansAndEventsAndStopsAfterTerminalStatus) {
  const Ids id = ids();
  const std::string log = id.dir + "/late.sqlite";
  Child pub(ts::binPath("grapple-test-logger-publisher"),
            plus(common(id, GetParam().publisher),
                 {"--topics", "capture_plan,detumble_plan,contact_event,contact_trace,capture_event,mission_status", "--count", "5",
                  "--rate", "50", "--wait-readers", "0", "--terminal", "STABILIZED", "--linger", "60"}),
            logs(id, "pub"));
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (pub.out().find("\"sent\"") == std::string::npos && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_NE(pub.out().find("\"sent\""), std::string::npos) << pub.err();
  Child logger(ts::binPath("grapple-logger"),
               plus(common(id, GetParam().logger), {"--log", log, "--until-terminal", "--drain", "1"}),
               logs(id, "logger"));
  ASSERT_EQ(logger.waitOrKill(std::chrono::seconds(30)), 0) << logger.err();
  const Json j = lastJsonLine(logger.out());
  EXPECT_EQ(j.at("stop_reason"), "terminal");
  EXPECT_EQ(j.at("terminal_phase"), "STABILIZED");
  EXPECT_EQ(j.at("samples_lost"), 8);  // the log lacks plans 0..3 of both plan topics
  EXPECT_NE(logger.err().find("warning: grapple/capture_plan from 'test-pub' starts at seq 4"), std::string::npos)
      << logger.err();
  Db db(log);
  expectSteps(db, "grapple/capture_plan", 4, 1);
  expectSteps(db, "grapple/detumble_plan", 4, 1);
  EXPECT_EQ(j.at("topics").at("grapple/capture_plan").at("missed_at_start"), 4);
  EXPECT_EQ(j.at("samples_missed_at_start"), 8);  // both plans: keep-last 1 kept only step 4
  EXPECT_EQ(j.at("topics").at("grapple/capture_plan").at("gaps"), 0);
  expectSteps(db, "grapple/contact_event", 0, 5);
  expectSteps(db, "grapple/contact_trace", 0, 5);
  EXPECT_EQ(db.scalar("SELECT group_concat(contact_id || ':' || ended_by_latch || truncated, ',') FROM contact_trace"),
            "1:11,2:00,3:10,4:01,5:10");
  expectSteps(db, "grapple/capture_event", 0, 5);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM mission_status WHERE writer_id = 'test-pub'"), "5");
  EXPECT_EQ(db.scalar("SELECT phase FROM mission_status WHERE writer_id = 'terminal-pub'"), "STABILIZED");
}
INSTANTIATE_TEST_SUITE_P(Pairs, LateLogger,
                         ::testing::Values(Pair{"fastdds", "cyclonedds"}, Pair{"cyclonedds", "fastdds"}),
                         [](const ::testing::TestParamInfo<Pair>& p) {
                           return std::string(p.param.publisher) + "_to_" + p.param.logger;
                         });

// --- defaults and errors ---------------------------------------------------------------------------

TEST(LoggerProcess, DefaultLogFileIsNamedAfterTheRunIdAndTimeoutStops) {
  const Ids id = ids();
  const ts::CommandResult r = ts::runCommand("cd '" + id.dir + "' && '" + ts::binPath("grapple-logger") +
                                             "' --domain " + std::to_string(id.domain) + " --run-id " + id.run +
                                             " --topics clock --timeout 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = lastJsonLine(r.out);
  EXPECT_EQ(j.at("log"), "grapple-" + id.run + ".sqlite");
  EXPECT_EQ(j.at("stop_reason"), "timeout");
  EXPECT_EQ(j.at("samples_logged"), 0);
  EXPECT_TRUE(fs::exists(id.dir + "/grapple-" + id.run + ".sqlite"));
  Db db(id.dir + "/grapple-" + id.run + ".sqlite");
  EXPECT_EQ(db.scalar("SELECT topics FROM run"), "grapple/clock");
}

TEST(LoggerProcess, BadInputIsOneLineAndNonZeroExit) {
  const Ids id = ids();
  const std::string bin = "'" + ts::binPath("grapple-logger") + "' ";
  const std::string missing = id.dir + "/no/such/dir/x.sqlite";
  sqlite3* created = nullptr;
  sqlite3_open((id.dir + "/exists.sqlite").c_str(), &created);
  sqlite3_exec(created, "CREATE TABLE t(x)", nullptr, nullptr, nullptr);
  sqlite3_close(created);
  struct Case {
    std::string args;
    int code;
    std::string message;  // expected start of stderr
  };
  const std::vector<Case> cases = {
      {"--log " + missing, 1,
       "grapple-logger: error: cannot create log file '" + missing + "': directory '" + id.dir +
           "/no/such/dir' does not exist"},
      {"--log " + id.dir, 1, "grapple-logger: error: cannot create log file '" + id.dir + "': it is a directory"},
      {"--log " + id.dir + "/exists.sqlite", 1, "grapple-logger: error: log file '" + id.dir + "/exists.sqlite' already exists"},
      {"--topics robot_states", 1, "grapple-logger: error: unknown topic 'robot_states'"},
      {"--bogus", 2, "grapple-logger: "},
      {"--domain x", 2, "grapple-logger: "},
      {"--dds opendds", 2, "grapple-logger: "},
      {"--timeout -1", 2, "grapple-logger: "},
      {"--drain nan", 2, "grapple-logger: --drain: 'nan' is not a finite number >= 0"},
      {"--batch-ms inf", 2, "grapple-logger: --batch-ms: 'inf' is not a finite number > 0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const auto start = std::chrono::steady_clock::now();
    const ts::CommandResult r = ts::runCommand("cd '" + id.dir + "' && " + bin + c.args);
    EXPECT_EQ(r.exit_code, c.code) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
    EXPECT_EQ(r.err.rfind(c.message, 0), 0u) << r.err;
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));  // fails before DDS waits
  }
  // The existing file was not touched.
  Db db(id.dir + "/exists.sqlite");
  EXPECT_EQ(db.scalar("SELECT count(*) FROM sqlite_master WHERE name = 't'"), "1");
}

}  // namespace

// grapple-monitor as a process against grapple-bus-demo, both vendor directions. Each test has
// its own domain id and run id (from pid and test name) so ctest -j runs them side by side;
// every child dies with the test (RAII kill + PR_SET_PDEATHSIG), every wait is bounded.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "grapple/bus/bus.hpp"
#include "grapple/test_support/child_process.hpp"
#include "grapple/test_support/test_ids.hpp"

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

using Child = grapple::test_support::ChildProcess;

// stdout/stderr in fresh temp files; the child does not inherit GRAPPLE_DDS.
grapple::test_support::ChildOptions logs() {
  static int counter = 0;
  const std::string base = ::testing::TempDir() + "grapple-monitor-" + std::to_string(getpid()) + "-" +
                           std::to_string(counter++);
  return {.stdout_path = base + ".out", .stderr_path = base + ".err", .env = {}, .unset_env = {"GRAPPLE_DDS"}};
}

// Domain and run id of this test: distinct per process and per test.
struct Ids {
  int domain;
  std::string run;
};
Ids ids() {
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  return {grapple::test_support::testDomain(name, 20, 180), grapple::test_support::testRunId(name, "mon-")};
}

std::vector<std::string> common(const Ids& id, const std::string& vendor) {
  return {"--dds", vendor, "--domain", std::to_string(id.domain), "--run-id", id.run};
}

struct Result {
  int code;
  std::string out, err;
};
Result monitor(std::vector<std::string> args, std::chrono::seconds limit = std::chrono::seconds(20)) {
  Child c(grapple::test_support::binPath("grapple-monitor"), args, logs());
  Result r;
  r.code = c.waitOrKill(limit);
  r.out = c.out();
  r.err = c.err();
  return r;
}

std::vector<json> jsonLines(const std::string& text) {
  std::vector<json> v;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) v.push_back(json::parse(line));  // throws (fails the test) if not JSON
  }
  return v;
}

std::vector<std::string> plus(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Demo on `writer_vendor`, monitor on `reader_vendor`: list, info, echo, hz.
void crossVendor(const std::string& writer_vendor, const std::string& reader_vendor) {
  const Ids id = ids();
  constexpr double kRateHz = 20.0;
  Child demo(grapple::test_support::binPath("grapple-bus-demo"),
             plus(common(id, writer_vendor), {"--rate", "20", "--duration", "60"}), logs());
  const auto mon = [&](std::vector<std::string> extra) {
    return monitor(plus(common(id, reader_vendor), extra));
  };

  // list: the demo's three topics, each with a writer of the demo's vendor.
  const Result list = mon({"--json", "--timeout", "3", "list"});
  ASSERT_EQ(list.code, 0) << list.err;
  bool robot_state = false;
  int topics = 0;
  for (const json& t : jsonLines(list.out)) {
    ++topics;
    EXPECT_GE(t.at("writers").get<int>(), 1) << t.dump();
    EXPECT_EQ(t.at("writer_vendors"), json::array({writer_vendor})) << t.dump();
    robot_state = robot_state || t.at("topic") == "grapple/robot_state";
  }
  EXPECT_EQ(topics, 3) << list.out;
  EXPECT_TRUE(robot_state) << list.out;

  // info: the writer endpoint with its vendor and the run partition.
  const Result info = mon({"info", "robot_state", "--json", "--timeout", "2"});
  ASSERT_EQ(info.code, 0) << info.err;
  const json i = json::parse(info.out);
  EXPECT_EQ(i.at("topic"), "grapple/robot_state");
  ASSERT_EQ(i.at("endpoints").size(), 1u) << info.out;
  EXPECT_EQ(i.at("endpoints")[0].at("kind"), "writer");
  EXPECT_EQ(i.at("endpoints")[0].at("vendor"), writer_vendor);
  EXPECT_EQ(i.at("endpoints")[0].at("partitions"), json::array({id.run}));

  // echo --once --json: one line that parses, with the demo's fields.
  const Result echo = mon({"echo", "grapple/robot_state", "--once", "--json", "--timeout", "10"});
  ASSERT_EQ(echo.code, 0) << echo.err;
  const std::vector<json> samples = jsonLines(echo.out);
  ASSERT_EQ(samples.size(), 1u) << echo.out;
  const json& s = samples[0];
  EXPECT_EQ(s.at("header").at("writer_id"), "bus-demo");
  EXPECT_EQ(s.at("q_rad").size(), 7u);
  EXPECT_EQ(s.at("base_pose_I").at("orientation"), json::parse("[1.0,0.0,0.0,0.0]"));
  EXPECT_EQ(s.at("header").at("step"), s.at("header").at("seq"));

  // echo YAML with --field and --count: N documents, each a number.
  const Result field = mon({"echo", "robot_state", "--field", "q_rad.3", "--count", "3", "--timeout", "10"});
  ASSERT_EQ(field.code, 0) << field.err;
  std::istringstream docs(field.out);
  std::string value, sep;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(std::getline(docs, value) && std::getline(docs, sep)) << field.out;
    EXPECT_LE(std::abs(std::stod(value)), 0.5) << value;  // demo: q = 0.5 sin(...)
    EXPECT_EQ(sep, "---");
  }

  // hz: near the demo's rate (shared machine: 30 %).
  const Result hz = mon({"hz", "clock", "--json", "--count", "2", "--timeout", "10"});
  ASSERT_EQ(hz.code, 0) << hz.err;
  const std::vector<json> reports = jsonLines(hz.out);
  ASSERT_EQ(reports.size(), 2u) << hz.out;
  EXPECT_NEAR(reports.back().at("rate_hz").get<double>(), kRateHz, 0.3 * kRateHz) << hz.out;
  EXPECT_TRUE(demo.running()) << "the demo died: " << demo.err();
}

TEST(MonitorProcess, CycloneMonitorSeesFastDdsWriter) { crossVendor("fastdds", "cyclonedds"); }
TEST(MonitorProcess, FastDdsMonitorSeesCycloneWriter) { crossVendor("cyclonedds", "fastdds"); }

// A plan written before the monitor starts still arrives: the monitor's reader is
// transient-local like the topic (a volatile reader would wait for the next plan forever).
void latePlan(const std::string& writer_vendor, const std::string& reader_vendor) {
  namespace bus = grapple::bus;
  const Ids id = ids();
  bus::ParticipantOptions po;
  po.vendor = bus::parseVendor(writer_vendor);
  po.domain = id.domain;
  po.run_id = id.run;
  po.name = "detumbler";
  const auto participant = bus::Participant::open(po);
  const auto writer = participant->createWriter(bus::kDetumblePlan);
  grapple::msg::DetumblePlan plan;
  plan.header.writer_id = "detumbler";
  plan.plan_id = 42;
  plan.capture_id = 1;
  plan.control_points_rad.assign(15, 0.25);
  plan.T_s = 12.5;
  writer->write(plan);  // no reader exists yet

  const Result echo = monitor(plus(common(id, reader_vendor),
                                   {"echo", "detumble_plan", "--once", "--json", "--timeout", "10"}));
  ASSERT_EQ(echo.code, 0) << echo.err;
  const json j = json::parse(echo.out);
  EXPECT_EQ(j.at("plan_id"), 42);
  EXPECT_EQ(j.at("T_s"), 12.5);
  EXPECT_EQ(j.at("control_points_rad").size(), 15u);
  EXPECT_EQ(j.at("header").at("writer_id"), "detumbler");
}

// The plant's contact trace (an event topic, transient-local): a monitor started after the
// episode ended echoes it, sequences and all.
void lateTrace(const std::string& writer_vendor, const std::string& reader_vendor) {
  namespace bus = grapple::bus;
  const Ids id = ids();
  bus::ParticipantOptions po;
  po.vendor = bus::parseVendor(writer_vendor);
  po.domain = id.domain;
  po.run_id = id.run;
  po.name = "plant";
  const auto participant = bus::Participant::open(po);
  const auto writer = participant->createWriter(bus::kContactTrace);
  grapple::msg::ContactTrace trace;
  trace.header.writer_id = "plant";
  trace.contact_id = 1;
  trace.start_time_s = 2.5;
  trace.end_time_s = 2.5 + 3 * 1e-5;
  trace.ended_by_latch = true;
  trace.t_s = {2.5, 2.5 + 1e-5, 2.5 + 2e-5};
  trace.penetration_m = {1e-7, 2e-7, 2.5e-7};
  trace.penetration_rate_m_s = {0.05, 0.03, 0.01};
  trace.force_N = {10.0, 200.0, 350.0};
  writer->write(trace);  // no reader exists yet

  const Result echo = monitor(plus(common(id, reader_vendor),
                                   {"echo", "grapple/contact_trace", "--once", "--json", "--timeout", "10"}));
  ASSERT_EQ(echo.code, 0) << echo.err;
  const json j = json::parse(echo.out);
  EXPECT_EQ(j.at("contact_id"), 1);
  EXPECT_EQ(j.at("ended_by_latch"), true);
  EXPECT_EQ(j.at("force_N"), json::parse("[10.0,200.0,350.0]"));
  EXPECT_EQ(j.at("t_s").size(), 3u);
}

TEST(MonitorProcess, LateCycloneMonitorGetsFastDdsContactTrace) { lateTrace("fastdds", "cyclonedds"); }
TEST(MonitorProcess, LateFastDdsMonitorGetsCycloneContactTrace) { lateTrace("cyclonedds", "fastdds"); }

TEST(MonitorProcess, LateCycloneMonitorGetsFastDdsPlan) { latePlan("fastdds", "cyclonedds"); }
TEST(MonitorProcess, LateFastDdsMonitorGetsCyclonePlan) { latePlan("cyclonedds", "fastdds"); }

TEST(MonitorProcess, TimeoutWithoutWriterExitsTwo) {
  const Ids id = ids();
  for (const char* vendor : {"cyclonedds", "fastdds"}) {
    SCOPED_TRACE(vendor);
    const auto start = Clock::now();
    const Result echo = monitor(plus(common(id, vendor), {"echo", "robot_state", "--timeout", "1"}));
    EXPECT_EQ(echo.code, 2) << echo.err;
    EXPECT_NE(echo.err.find("no sample on grapple/robot_state for 1 s"), std::string::npos) << echo.err;
    EXPECT_TRUE(echo.out.empty()) << echo.out;
    EXPECT_LT(Clock::now() - start, std::chrono::seconds(8));
    const Result hz = monitor(plus(common(id, vendor), {"hz", "clock", "--timeout", "1"}));
    EXPECT_EQ(hz.code, 2) << hz.err;
    const Result list = monitor(plus(common(id, vendor), {"list", "--timeout", "1"}));
    EXPECT_EQ(list.code, 2) << list.out << list.err;  // nothing in this run id
    EXPECT_NE(list.err.find("no topics seen"), std::string::npos) << list.err;
  }
}

TEST(MonitorProcess, BadInputGivesOneLineAndNonZeroExit) {
  const std::vector<std::vector<std::string>> cases = {
      {"echo", "robot_states"},
      {"--dds", "opendds", "list"},
      {"list", "--domain"},
      {"--domain", "x", "list"},
      {"echo", "robot_state", "--field", "q_radd"},
      {"hz"},
      {"bogus"},
  };
  for (const auto& args : cases) {
    std::string shown;
    for (const std::string& a : args) shown += a + " ";
    SCOPED_TRACE(shown);
    const Result r = monitor(args, std::chrono::seconds(10));
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.code, -1) << "hung";
    EXPECT_TRUE(r.out.empty()) << r.out;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
    EXPECT_EQ(r.err.rfind("grapple-monitor: error: ", 0), 0u) << r.err;
  }
  const Result topic = monitor({"echo", "robot_states"});
  EXPECT_NE(topic.err.find("grapple/robot_state,"), std::string::npos) << topic.err;
}

TEST(MonitorProcess, CtrlCExitsCleanly) {
  const Ids id = ids();
  Child echo(grapple::test_support::binPath("grapple-monitor"), plus(common(id, "cyclonedds"), {"echo", "robot_state"}),
             logs());
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  ASSERT_TRUE(echo.running()) << echo.err();
  echo.signal(SIGINT);
  EXPECT_EQ(echo.waitOrKill(std::chrono::seconds(5)), 0) << echo.err();
  EXPECT_TRUE(echo.err().empty()) << echo.err();
}

}  // namespace

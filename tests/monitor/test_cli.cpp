// grapple-monitor's logic without a bus: flag parsing, the echo/hz loops over a fake source
// on a fake clock, list/info formatting.
#include <gtest/gtest.h>

#include <cstdlib>
#include <deque>
#include <sstream>

#include "grapple/monitor/cli.hpp"
#include "grapple/monitor/json.hpp"

namespace grapple::monitor {
namespace {

struct Parsed {
  std::optional<Options> options;
  int code = -1;
  std::string out, err;
  std::string args;  // for failure messages
};

Parsed parse(std::vector<std::string> args) {
  args.insert(args.begin(), "grapple-monitor");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  auto r = parseCommandLine(static_cast<int>(argv.size()), argv.data(), out, err);
  Parsed p;
  if (auto* o = std::get_if<Options>(&r)) p.options = *o;
  if (auto* c = std::get_if<int>(&r)) p.code = *c;
  for (const std::string& a : args) p.args += a + " ";
  p.out = out.str();
  p.err = err.str();
  return p;
}

// One line on stderr, prefixed, non-zero exit.
void expectOneLineError(const Parsed& p, const std::string& needle) {
  SCOPED_TRACE(p.args);
  EXPECT_FALSE(p.options);
  EXPECT_EQ(p.code, kExitUsage);
  EXPECT_EQ(p.err.rfind("grapple-monitor: error: ", 0), 0u) << p.err;
  ASSERT_FALSE(p.err.empty());
  EXPECT_EQ(p.err.find('\n'), p.err.size() - 1) << "not one line: " << p.err;
  EXPECT_NE(p.err.find(needle), std::string::npos) << p.err;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override { unsetenv("GRAPPLE_DDS"); }
  void TearDown() override { unsetenv("GRAPPLE_DDS"); }
};

TEST_F(Cli, GlobalFlagsBeforeOrAfterTheSubcommand) {
  const Parsed a = parse({"--dds", "fastdds", "--domain", "7", "echo", "robot_state", "--once"});
  ASSERT_TRUE(a.options) << a.err;
  EXPECT_EQ(a.options->command, Command::kEcho);
  EXPECT_EQ(a.options->vendor, "fastdds");
  EXPECT_EQ(a.options->domain, 7);
  EXPECT_EQ(a.options->topic->name, "grapple/robot_state");
  EXPECT_EQ(a.options->count, 1u);
  const Parsed b = parse({"hz", "grapple/clock", "--domain", "9", "--run-id", "r1", "--json",
                          "--timeout", "1.5", "--window", "20", "--count", "3"});
  ASSERT_TRUE(b.options) << b.err;
  EXPECT_EQ(b.options->command, Command::kHz);
  EXPECT_EQ(b.options->domain, 9);
  EXPECT_EQ(b.options->run_id, "r1");
  EXPECT_TRUE(b.options->json);
  EXPECT_EQ(b.options->timeout_s, 1.5);
  EXPECT_EQ(b.options->window, 20u);
  EXPECT_EQ(b.options->count, 3u);
  EXPECT_EQ(b.options->vendor, "cyclonedds");
  const Parsed c = parse({"list"});
  ASSERT_TRUE(c.options);
  EXPECT_EQ(c.options->command, Command::kList);
  EXPECT_FALSE(c.options->timeout_s);
}

TEST_F(Cli, VendorDefaultsFromEnvironment) {
  setenv("GRAPPLE_DDS", "fastdds", 1);
  EXPECT_EQ(parse({"list"}).options->vendor, "fastdds");
  EXPECT_EQ(parse({"list", "--dds", "cyclonedds"}).options->vendor, "cyclonedds");
  setenv("GRAPPLE_DDS", "opendds", 1);
  expectOneLineError(parse({"list"}), "GRAPPLE_DDS");
}

TEST_F(Cli, BadInputIsOneLineAndNonZero) {
  expectOneLineError(parse({"echo", "robot_states"}), "grapple/mission_status");
  expectOneLineError(parse({"--dds", "opendds", "list"}), "opendds");
  expectOneLineError(parse({"--domain"}), "--domain");
  expectOneLineError(parse({"list", "--domain"}), "--domain");
  expectOneLineError(parse({"--domain", "echo", "clock"}), "--domain");
  expectOneLineError(parse({"--domain", "300", "list"}), "--domain");
  expectOneLineError(parse({"echo"}), "topic");
  expectOneLineError(parse({}), "subcommand");
  expectOneLineError(parse({"frobnicate"}), "frobnicate");
  expectOneLineError(parse({"echo", "clock", "--count", "0"}), "--count");
  expectOneLineError(parse({"echo", "clock", "--timeout", "-1"}), "--timeout");
  expectOneLineError(parse({"echo", "robot_state", "--field", "q_radd"}), "fields at the top level");
  expectOneLineError(parse({"echo", "robot_state", "--field", "base_pose_I.orientation.4"}),
                     "out of range");
}

TEST_F(Cli, HelpGoesToStdoutWithExitZero) {
  const Parsed p = parse({"--help"});
  EXPECT_EQ(p.code, kExitOk);
  EXPECT_NE(p.out.find("echo"), std::string::npos);
  EXPECT_TRUE(p.err.empty());
}

// ---- loops ----------------------------------------------------------------------------------

// Samples at fixed times on a fake clock; waiting without a sample advances the clock.
class FakeSource : public SampleSource {
 public:
  FakeSource(double& clock, std::deque<std::pair<double, Json>> samples)
      : clock_(clock), samples_(std::move(samples)) {}
  bool next(Json* out, std::chrono::nanoseconds timeout) override {
    const double deadline = clock_ + std::chrono::duration<double>(timeout).count();
    if (!samples_.empty() && samples_.front().first <= deadline) {
      clock_ = std::max(clock_, samples_.front().first);
      if (out) *out = samples_.front().second;
      samples_.pop_front();
      return true;
    }
    clock_ = deadline;
    return false;
  }

 private:
  double& clock_;
  std::deque<std::pair<double, Json>> samples_;
};

struct Harness {
  double clock = 100.0;
  std::atomic<bool> stop{false};
  std::ostringstream out, err;
  RunContext ctx{out, err, stop, [this] { return clock; }};
};

Options echoOptions() {
  Options o;
  o.command = Command::kEcho;
  o.topic = &resolveTopic("mission_status");
  return o;
}

std::deque<std::pair<double, Json>> statusSamples(int n, double t0, double dt) {
  std::deque<std::pair<double, Json>> s;
  for (int i = 0; i < n; ++i) {
    msg::MissionStatus m;
    m.header.step = static_cast<std::uint64_t>(i);
    m.phase = msg::Phase::kApproach;
    s.emplace_back(t0 + i * dt, toJson(m));
  }
  return s;
}

TEST(Loops, EchoYamlDocumentsAndCount) {
  Harness h;
  FakeSource src(h.clock, statusSamples(5, 100.5, 0.1));
  Options o = echoOptions();
  o.count = 2;
  EXPECT_EQ(runEcho(src, o, h.ctx), kExitOk);
  const std::string text = h.out.str();
  EXPECT_EQ(text.rfind("header:\n  step: 0\n", 0), 0u) << text;
  EXPECT_NE(text.find("phase: APPROACH\n"), std::string::npos);
  EXPECT_NE(text.find("---\nheader:\n  step: 1\n"), std::string::npos);
  EXPECT_EQ(text.size() - text.rfind("---\n"), 4u);  // ends with the separator
  EXPECT_EQ(text.find("step: 2"), std::string::npos);
}

TEST(Loops, EchoJsonLinesWithField) {
  Harness h;
  FakeSource src(h.clock, statusSamples(3, 100.1, 0.1));
  Options o = echoOptions();
  o.json = true;
  o.count = 3;
  o.field = FieldPath::parse("header.step");
  EXPECT_EQ(runEcho(src, o, h.ctx), kExitOk);
  EXPECT_EQ(h.out.str(), "0\n1\n2\n");
}

TEST(Loops, EchoFieldIndexPastARealArrayThrows) {
  Harness h;
  msg::RobotState r;
  r.q_rad = {1.0, 2.0};
  FakeSource src(h.clock, {{100.1, toJson(r)}});
  Options o = echoOptions();
  o.topic = &resolveTopic("robot_state");
  o.field = FieldPath::parse("q_rad.5");
  o.field->validate(defaultSampleJson(*o.topic));  // passes: size unknown before data
  EXPECT_THROW(runEcho(src, o, h.ctx), FieldError);
}

TEST(Loops, EchoEndsWhenTheOutputCloses) {
  Harness h;
  FakeSource src(h.clock, statusSamples(5, 100.1, 0.1));
  h.out.setstate(std::ios::badbit);  // what a closed pipe does to std::cout
  EXPECT_EQ(runEcho(src, echoOptions(), h.ctx), kExitOk);
  EXPECT_LT(h.clock, 100.15);  // returned after the first sample, did not drain the rest
}

TEST(Loops, EchoTimeoutExitsTwoAfterSilence) {
  Harness h;
  FakeSource src(h.clock, statusSamples(2, 100.2, 0.2));
  Options o = echoOptions();
  o.json = true;
  o.timeout_s = 1.0;
  EXPECT_EQ(runEcho(src, o, h.ctx), kExitTimeout);
  EXPECT_NEAR(h.clock, 100.4 + 1.0, 1e-6);  // one second after the last sample, not before
  EXPECT_NE(h.err.str().find("no sample on grapple/mission_status for 1 s"), std::string::npos)
      << h.err.str();
  EXPECT_NE(h.err.str().find("2 received"), std::string::npos);
}

TEST(Loops, EchoStopsCleanlyOnCtrlC) {
  Harness h;
  FakeSource src(h.clock, {});
  h.stop = true;
  EXPECT_EQ(runEcho(src, echoOptions(), h.ctx), kExitOk);
}

TEST(Loops, HzReportsOncePerSecondWithTheRate) {
  Harness h;
  FakeSource src(h.clock, statusSamples(400, 100.01, 0.02));  // 50 Hz for 8 s
  Options o = echoOptions();
  o.command = Command::kHz;
  o.json = true;
  o.count = 3;
  o.window = 25;
  EXPECT_EQ(runHz(src, o, h.ctx), kExitOk);
  std::istringstream lines(h.out.str());
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    const Json r = Json::parse(line);
    EXPECT_NEAR(r.at("rate_hz").get<double>(), 50.0, 1e-6);
    EXPECT_NEAR(r.at("min_s").get<double>(), 0.02, 1e-9);
    EXPECT_NEAR(r.at("std_s").get<double>(), 0.0, 1e-9);
    EXPECT_EQ(r.at("periods"), 25);
    EXPECT_EQ(r.at("topic"), "grapple/mission_status");
    ++n;
  }
  EXPECT_EQ(n, 3);
  EXPECT_NEAR(h.clock, 103.0, 0.03);  // three reports, one per second
}

TEST(Loops, HzTextAndTimeout) {
  Harness h;
  FakeSource src(h.clock, statusSamples(60, 100.05, 0.05));  // 20 Hz for 3 s, then silence
  Options o = echoOptions();
  o.command = Command::kHz;
  o.timeout_s = 2.0;
  EXPECT_EQ(runHz(src, o, h.ctx), kExitTimeout);
  const std::string text = h.out.str();
  EXPECT_EQ(text.rfind("average rate: 20.000\n\tmin: 0.050s max: 0.050s std dev: 0.00000s window: ", 0),
            0u)
      << text;
  EXPECT_NE(h.err.str().find("no sample"), std::string::npos);
}

// ---- list / info ---------------------------------------------------------------------------

bus::EndpointInfo endpoint(bool writer, const char* vendor, std::vector<std::string> partitions) {
  bus::EndpointInfo e;
  e.topic = "grapple/robot_state";
  e.type_name = "grapple::idl::RobotState";
  e.is_writer = writer;
  e.vendor = vendor;
  e.participant_guid = writer ? "010f0000aaaa" : "01120000bbbb";
  e.participant_name = writer ? "bus-demo" : "";
  e.qos.reliable = true;
  e.qos.history_depth = -1;
  e.qos.partitions = std::move(partitions);
  return e;
}

std::vector<bus::TopicInfo> discovered() {
  bus::TopicInfo t{"grapple/robot_state", "grapple::idl::RobotState", 2, 1,
                   {endpoint(true, "fastdds", {"run-a"}), endpoint(true, "cyclonedds", {"run-b"}),
                    endpoint(false, "cyclonedds", {"run-a"})}};
  bus::TopicInfo c{"grapple/clock", "grapple::idl::Clock", 1, 0, {endpoint(true, "fastdds", {"run-b"})}};
  c.endpoints[0].topic = "grapple/clock";
  return {t, c};
}

TEST(Format, ListJsonAndText) {
  std::ostringstream js;
  printList(discovered(), true, js);
  std::istringstream lines(js.str());
  std::string line;
  std::getline(lines, line);
  const Json first = Json::parse(line);
  EXPECT_EQ(first.at("topic"), "grapple/robot_state");
  EXPECT_EQ(first.at("writers"), 2);
  EXPECT_EQ(first.at("readers"), 1);
  EXPECT_EQ(first.at("writer_vendors"), Json::parse(R"(["fastdds","cyclonedds"])"));
  std::ostringstream text;
  printList(discovered(), false, text);
  EXPECT_NE(text.str().find("grapple/robot_state  [grapple::idl::RobotState]  writers: 2 "
                            "(fastdds, cyclonedds)  readers: 1\n"),
            std::string::npos)
      << text.str();
}

TEST(Format, FilterByRunRecounts) {
  const auto a = filterByRun(discovered(), "run-a");
  ASSERT_EQ(a.size(), 1u);  // clock has no endpoint in run-a
  EXPECT_EQ(a[0].writers, 1);
  EXPECT_EQ(a[0].readers, 1);
  EXPECT_EQ(a[0].endpoints[0].vendor, "fastdds");
  EXPECT_EQ(filterByRun(discovered(), "").size(), 2u);
  EXPECT_TRUE(filterByRun(discovered(), "run-z").empty());
}

TEST(Format, InfoShowsQosVendorAndPartitions) {
  const auto topics = discovered();
  std::ostringstream js;
  printInfo(resolveTopic("robot_state"), &topics[0], true, js);
  const Json j = Json::parse(js.str());
  EXPECT_EQ(j.at("qos_profile"), "state");
  EXPECT_EQ(j.at("message_type"), "grapple::msg::RobotState");
  EXPECT_EQ(j.at("endpoints").size(), 3u);
  EXPECT_EQ(j.at("endpoints")[0].at("vendor"), "fastdds");
  EXPECT_EQ(j.at("endpoints")[0].at("partitions"), Json::parse(R"(["run-a"])"));
  EXPECT_EQ(j.at("endpoints")[0].at("history_depth"), -1);
  std::ostringstream text;
  printInfo(resolveTopic("robot_state"), &topics[0], false, text);
  EXPECT_NE(text.str().find("Writer count: 2\n"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("  Vendor: fastdds\n  Participant: bus-demo (010f0000aaaa)\n"),
            std::string::npos)
      << text.str();
  EXPECT_NE(text.str().find("  QoS: reliable, volatile, keep-all\n  Partitions: run-a\n"),
            std::string::npos);
}

}  // namespace
}  // namespace grapple::monitor

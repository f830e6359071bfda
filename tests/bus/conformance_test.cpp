// The bus conformance suite (style.md 5, after ROS 2's call_for_each_rmw_implementation): every
// multi-process test runs for the 4 (writer vendor, reader vendor) pairs; grapple-bus-probe is
// the other process. Each test picks its own domain and run id (pid + test name) so ctest -j
// can run them side by side; a Child is killed when its test ends, passes or not.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <thread>

#include <fmt/format.h>

#include "grapple/bus/bus.hpp"
#include "grapple/test_support/child_process.hpp"
#include "grapple/test_support/test_ids.hpp"
#include "samples.hpp"
#include "vendor_pairs.hpp"

namespace grapple::bus {
namespace {

using namespace std::chrono_literals;
using Child = test_support::ChildProcess;
using testing::makeSample;
// The other process of most tests.
std::string probePath() { return test_support::binPath("grapple-bus-probe"); }
using Clock = std::chrono::steady_clock;

using testing::Pair;
using testing::pairName;

// Reads lines until one starts with `prefix`; fails (with the child's transcript) otherwise.
::testing::AssertionResult expectLine(Child& c, const std::string& prefix,
                                        std::chrono::milliseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    const std::optional<std::string> line = c.readLine(left);
    if (!line) break;
    if (line->rfind(prefix, 0) == 0) return ::testing::AssertionSuccess();
    if (line->rfind("FAIL", 0) == 0) break;
  }
  return ::testing::AssertionFailure()
         << "probe " << c.pid() << " did not print '" << prefix << "' within " << timeout.count()
         << " ms; its output:\n" << c.transcript();
}

class Conformance : public ::testing::TestWithParam<Pair> {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    name_ = std::string(info->test_suite_name()) + "." + info->name();
    domain_ = test_support::testDomain(name_);
    run_ = test_support::testRunId(name_);
  }

  std::unique_ptr<Participant> open(Vendor v, const std::string& run_id) const {
    ParticipantOptions o;
    o.vendor = v;
    o.domain = domain_;
    o.run_id = run_id;
    o.name = "conformance-test";
    return Participant::open(o);
  }

  std::vector<std::string> probeArgs(const std::string& command, Vendor v, const std::string& topic,
                                     const std::string& run_id,
                                     std::vector<std::string> extra) const {
    std::vector<std::string> a{command, "--dds", std::string(vendorName(v)), "--domain",
                               std::to_string(domain_), "--run-id", run_id, "--topic", topic};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }

  std::string name_;
  int domain_ = 0;
  std::string run_;
};

// Every message type, all fields, with empty, short and long sequences (and strings): 100k
// elements on plans and events, 2,000 on states and commands (synchronous sends, bus.hpp).
TEST_P(Conformance, EveryTypeRoundTripsWithAllFields) {
  const Pair pair = GetParam();
  const std::vector<std::size_t> sizes{0, 7, 100000};
  static constexpr std::size_t kMaxStateSize = 2000;
  Child probe(probePath(), probeArgs("read", pair.reader, "all", run_,
                                     {"--count", "3", "--sizes", "0,7,100000", "--max-state-size",
                                      std::to_string(kMaxStateSize), "--timeout-ms", "20000"}));
  ASSERT_TRUE(expectLine(probe, "READY", 15s));
  auto p = open(pair.writer, run_);
  std::vector<std::function<void(std::uint64_t)>> writes;
  std::vector<std::shared_ptr<void>> keep;
  forEachTopic([&](const auto& topic) {
    using T = typename std::decay_t<decltype(topic)>::Message;
    std::shared_ptr<Writer<T>> w = p->createWriter(topic);
    w->requireMatch(1, 15s);
    keep.push_back(w);
    const bool state = topic.qos == QosProfile::kState || topic.qos == QosProfile::kCommand;
    writes.push_back([w, &sizes, state](std::uint64_t k) {
      w->write(makeSample<T>(k, state ? std::min(sizes[k], kMaxStateSize) : sizes[k]));
    });
  });
  ASSERT_TRUE(expectLine(probe, "MATCHED", 15s));
  for (std::uint64_t k = 0; k < sizes.size(); ++k) {
    for (auto& write : writes) write(k);
    // Lockstep with the probe: keep-last-1 plan topics would otherwise keep only the latest.
    ASSERT_TRUE(expectLine(probe, fmt::format("GOT {}", k), 30s)) << "size " << sizes[k];
  }
  ASSERT_TRUE(expectLine(probe, "OK 3", 10s));
  EXPECT_EQ(probe.wait(10s), 0);
}

// Keep-all reliable: 10,000 samples, in order, none lost, to a reader slower than the writer.
TEST_P(Conformance, ReliableDeliversTenThousandInOrderToSlowReader) {
  const Pair pair = GetParam();
  Child probe(probePath(), probeArgs("read", pair.reader, std::string(kRobotState.name), run_,
                                     {"--count", "10000", "--sizes", "7", "--slow-us", "20",
                                      "--timeout-ms", "20000"}));
  auto p = open(pair.writer, run_);
  auto w = p->createWriter(kRobotState);
  w->requireMatch(1, 15s);
  ASSERT_TRUE(expectLine(probe, "MATCHED", 15s));
  for (std::uint64_t i = 0; i < 10000; ++i) w->write(makeSample<msg::RobotState>(i, 7));
  ASSERT_TRUE(expectLine(probe, "OK 10000", 60s));
  EXPECT_EQ(probe.wait(10s), 0);
}

// Transient-local: a reader created after the writes gets the latest plan (keep-last 1) and the
// last 256 events (keep-last 256, bus/src/qos.hpp), nothing older.
TEST_P(Conformance, LateJoinerGetsLatestPlanAndRecentEvents) {
  const Pair pair = GetParam();
  Child capture(probePath(), probeArgs("write", pair.writer, std::string(kCapturePlan.name), run_,
                                       {"--count", "3", "--wait-readers", "0"}));
  Child detumble(probePath(), probeArgs("write", pair.writer, std::string(kDetumblePlan.name), run_,
                                        {"--count", "3", "--wait-readers", "0"}));
  Child status(probePath(), probeArgs("write", pair.writer, std::string(kMissionStatus.name), run_,
                                      {"--count", "300", "--wait-readers", "0"}));
  ASSERT_TRUE(expectLine(capture, "WROTE 3", 15s));
  ASSERT_TRUE(expectLine(detumble, "WROTE 3", 15s));
  ASSERT_TRUE(expectLine(status, "WROTE 300", 15s));

  auto p = open(pair.reader, run_);
  auto capture_r = p->createReader(kCapturePlan);
  auto detumble_r = p->createReader(kDetumblePlan);
  auto status_r = p->createReader(kMissionStatus);

  msg::CapturePlan cp;
  ASSERT_TRUE(capture_r->take(cp, 15s));
  EXPECT_EQ(cp, makeSample<msg::CapturePlan>(2, 7));
  EXPECT_EQ(cp.plan_id, 3u);
  msg::DetumblePlan dp;
  ASSERT_TRUE(detumble_r->take(dp, 15s));
  EXPECT_EQ(dp, makeSample<msg::DetumblePlan>(2, 7));
  msg::MissionStatus ms;
  for (std::uint64_t i = 300 - 256; i < 300; ++i) {
    ASSERT_TRUE(status_r->take(ms, 15s)) << "event " << i;
    EXPECT_EQ(ms, makeSample<msg::MissionStatus>(i, 7)) << "event " << i;
  }
  EXPECT_FALSE(capture_r->take(cp, 300ms)) << "got an older plan, index " << cp.header.seq;
  EXPECT_FALSE(detumble_r->take(dp, 10ms));
  EXPECT_FALSE(status_r->take(ms, 10ms)) << "got event " << ms.header.seq;
}

// The plant's contact traces (one per episode, up to 20,000 sub-steps each): a reader created
// after 20 episodes ended gets the last 16 whole, in order, nothing older (the logger may match
// the plant's trace writer late).
TEST_P(Conformance, LateJoinerGetsTheLastSixteenContactTraces) {
  const Pair pair = GetParam();
  const std::size_t sizes[2] = {170, 20000};  // a 1.7 ms impact at 10 us; the plant's capacity
  Child trace(probePath(), probeArgs("write", pair.writer, std::string(kContactTrace.name), run_,
                                     {"--count", "20", "--sizes", "170,20000", "--wait-readers", "0"}));
  ASSERT_TRUE(expectLine(trace, "WROTE 20", 30s));
  auto p = open(pair.reader, run_);
  auto trace_r = p->createReader(kContactTrace);
  msg::ContactTrace ct;
  for (std::uint64_t i = 4; i < 20; ++i) {
    ASSERT_TRUE(trace_r->take(ct, 15s)) << "trace " << i;
    EXPECT_EQ(ct, makeSample<msg::ContactTrace>(i, sizes[i % 2])) << "trace " << i;
  }
  EXPECT_FALSE(trace_r->take(ct, 300ms)) << "got trace " << ct.header.seq;
}

// Two writers that both call themselves "controller" (header.writer_id is plain data): the
// reader tells them apart by lastWriter(), the middleware's identity of each sample's writer.
TEST_P(Conformance, LastWriterTellsTwoWritersOfOneNameApart) {
  const Pair pair = GetParam();
  const std::string topic(kActuatorCommand.name);
  auto p = open(pair.reader, run_);
  auto r = p->createReader(kActuatorCommand);
  EXPECT_EQ(r->lastWriter(), 0u);
  Child a(probePath(), probeArgs("write", pair.writer, topic, run_, {"--count", "5", "--writer-id", "controller", "--go"}));
  Child b(probePath(), probeArgs("write", pair.writer, topic, run_,
                                 {"--count", "5", "--first", "100", "--writer-id", "controller", "--go"}));
  // Volatile samples are safe only once both sides matched (the writer's match alone is not:
  // a reader that has not matched it yet starts after them, seen under load).
  r->requireMatch(2, 15s);
  ASSERT_TRUE(expectLine(a, "MATCHED", 15s));
  ASSERT_TRUE(expectLine(b, "MATCHED", 15s));
  a.writeLine("GO");
  b.writeLine("GO");
  std::map<std::uint64_t, std::vector<std::uint64_t>> by_writer;  // lastWriter -> header.seq
  msg::ActuatorCommand c;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(r->take(c, 20s)) << "sample " << i;
    EXPECT_EQ(c.header.writer_id, "controller");
    EXPECT_NE(r->lastWriter(), 0u);
    by_writer[r->lastWriter()].push_back(c.header.seq);
  }
  ASSERT_EQ(by_writer.size(), 2u);
  for (const auto& [writer, seqs] : by_writer) {
    ASSERT_EQ(seqs.size(), 5u) << writer;
    const std::uint64_t first = seqs.front() < 100 ? 0 : 100;  // all of one probe's, in order
    for (std::size_t k = 0; k < seqs.size(); ++k) EXPECT_EQ(seqs[k], first + k) << writer;
  }
}

// Two concurrent runs on one domain: each reader sees only its own run's writer.
TEST_P(Conformance, PartitionsIsolateConcurrentRuns) {
  const Pair pair = GetParam();
  const std::string run_a = run_ + "-a";
  const std::string run_b = run_ + "-b";
  const std::string topic(kRobotState.name);
  Child a(probePath(), probeArgs("write", pair.writer, topic, run_a,
                                 {"--count", "50", "--writer-id", "writer-a", "--go"}));
  Child b(probePath(), probeArgs("write", pair.writer, topic, run_b,
                                 {"--count", "50", "--writer-id", "writer-b", "--go"}));
  auto pa = open(pair.reader, run_a);
  auto pb = open(pair.reader, run_b);
  auto ra = pa->createReader(kRobotState);
  auto rb = pb->createReader(kRobotState);
  ra->requireMatch(1, 15s);
  rb->requireMatch(1, 15s);
  ASSERT_TRUE(expectLine(a, "MATCHED", 15s));
  ASSERT_TRUE(expectLine(b, "MATCHED", 15s));
  std::this_thread::sleep_for(300ms);  // time for a wrong match to show up, were there one
  EXPECT_EQ(ra->matchedWriters(), 1);
  EXPECT_EQ(rb->matchedWriters(), 1);
  a.writeLine("GO");
  b.writeLine("GO");
  for (auto [reader, id] : {std::pair{ra.get(), "writer-a"}, std::pair{rb.get(), "writer-b"}}) {
    msg::RobotState s;
    for (std::uint64_t i = 0; i < 50; ++i) {
      ASSERT_TRUE(reader->take(s, 15s)) << id << " sample " << i;
      EXPECT_EQ(s.header.writer_id, id);
      EXPECT_EQ(s.header.seq, i);
    }
    EXPECT_FALSE(reader->take(s, 300ms)) << "extra sample from " << s.header.writer_id;
  }
}

// No peer: waitForMatch returns false after the time-out, requireMatch throws a clear BusError.
TEST_P(Conformance, WaitForMatchTimesOutWithClearError) {
  const Pair pair = GetParam();
  auto pw = open(pair.writer, run_ + "-alone-w");
  auto pr = open(pair.reader, run_ + "-alone-r");
  auto w = pw->createWriter(kActuatorCommand);
  auto r = pr->createReader(kCapturePlan);
  const Clock::time_point t0 = Clock::now();
  EXPECT_FALSE(w->waitForMatch(1, 300ms));
  const auto waited = Clock::now() - t0;
  EXPECT_GE(waited, 300ms);
  EXPECT_LT(waited, 3s);
  EXPECT_FALSE(r->waitForMatch(1, 100ms));
  try {
    w->requireMatch(1, 200ms);
    FAIL() << "requireMatch did not throw";
  } catch (const BusError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("grapple/actuator_command"), std::string::npos) << what;
    EXPECT_NE(what.find("timed out after 200 ms"), std::string::npos) << what;
    EXPECT_NE(what.find(std::string(vendorName(pair.writer))), std::string::npos) << what;
    EXPECT_NE(what.find(run_ + "-alone-w"), std::string::npos) << what;
  }
  EXPECT_THROW(r->requireMatch(1, 50ms), BusError);
}

// Discovery reports the other process's endpoint with its vendor (from the GUID), type and QoS.
TEST_P(Conformance, DiscoveryReportsRemoteEndpoints) {
  const Pair pair = GetParam();
  Child probe(probePath(), probeArgs("write", pair.writer, std::string(kCapturePlan.name), run_,
                                     {"--count", "1", "--wait-readers", "0"}));
  ASSERT_TRUE(expectLine(probe, "WROTE 1", 15s));
  auto p = open(pair.reader, "");  // discovery covers all partitions
  const Clock::time_point deadline = Clock::now() + 15s;
  std::optional<EndpointInfo> found;
  while (!found && Clock::now() < deadline) {
    for (const TopicInfo& t : p->discoverTopics(200ms)) {
      if (t.name != kCapturePlan.name) continue;
      for (const EndpointInfo& e : t.endpoints) {
        if (e.is_writer && std::find(e.qos.partitions.begin(), e.qos.partitions.end(), run_) !=
                               e.qos.partitions.end()) {
          found = e;
          EXPECT_EQ(t.type_name, "grapple::idl::CapturePlan");
          EXPECT_GE(t.writers, 1);
        }
      }
    }
  }
  ASSERT_TRUE(found) << "no writer of " << kCapturePlan.name << " in partition " << run_;
  EXPECT_EQ(found->vendor, vendorName(pair.writer));
  EXPECT_TRUE(found->qos.reliable);
  EXPECT_TRUE(found->qos.transient_local);
  // HISTORY travels only between Cyclone peers; otherwise "unknown" (0), never a guessed default.
  EXPECT_EQ(found->qos.history_depth,
            pair.writer == Vendor::kCycloneDds && pair.reader == Vendor::kCycloneDds ? 1 : 0);
  EXPECT_EQ(found->participant_guid.size(), 24u);
  EXPECT_EQ(found->participant_name, "probe");
}

// A dozen participants of both vendors on one host and domain (more than Cyclone's default
// 10 participant indices), started interleaved: every observer discovers every writer.
TEST(Crowd, TwelveMixedParticipantsAllDiscovered) {
  const std::string name = "Crowd.TwelveMixedParticipantsAllDiscovered";
  const int domain = test_support::testDomain(name);
  const std::string run = test_support::testRunId(name);
  std::vector<std::unique_ptr<Child>> probes;
  for (int i = 0; i < 12; ++i) {
    const Vendor v = i % 2 == 0 ? Vendor::kCycloneDds : Vendor::kFastDds;
    probes.push_back(std::make_unique<Child>(
        probePath(), std::vector<std::string>{"write", "--dds", std::string(vendorName(v)),
                                              "--domain", std::to_string(domain), "--run-id", run,
                                              "--topic", std::string(kClock.name), "--count", "1",
                                              "--wait-readers", "0"}));
  }
  for (auto& p : probes) ASSERT_TRUE(expectLine(*p, "WROTE 1", 30s));
  for (Vendor observer : {Vendor::kCycloneDds, Vendor::kFastDds}) {
    ParticipantOptions o;
    o.vendor = observer;
    o.domain = domain;
    auto p = Participant::open(o);
    int writers = 0;
    const Clock::time_point deadline = Clock::now() + 30s;
    while (writers < 12 && Clock::now() < deadline) {
      writers = 0;
      for (const TopicInfo& t : p->discoverTopics(250ms)) {
        if (t.name != kClock.name) continue;
        for (const EndpointInfo& e : t.endpoints) {
          if (e.is_writer && !e.qos.partitions.empty() && e.qos.partitions[0] == run) ++writers;
        }
      }
    }
    EXPECT_EQ(writers, 12) << "observer " << vendorName(observer);
  }
}

INSTANTIATE_TEST_SUITE_P(VendorPairs, Conformance,
                         ::testing::Values(Pair{Vendor::kCycloneDds, Vendor::kCycloneDds},
                                           Pair{Vendor::kFastDds, Vendor::kFastDds},
                                           Pair{Vendor::kCycloneDds, Vendor::kFastDds},
                                           Pair{Vendor::kFastDds, Vendor::kCycloneDds}),
                         pairName);

// The user's vendor configuration replaces ours when set (bus.hpp "Transport defaults"): two
// probes configured by the environment talk to each other, and a participant with our
// defaults cannot see them.
class Overrides : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    name_ = std::string(info->test_suite_name()) + "." + info->name();
    domain_ = test_support::testDomain(name_);
    run_ = test_support::testRunId(name_);
    file_ = "/tmp/grapple-" + run_ + ".xml";
  }
  void TearDown() override { std::remove(file_.c_str()); }

  void writeFile(const std::string& text) const {
    FILE* f = std::fopen(file_.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }

  // Probes configured by `env` reach each other; our default participant sees no writer.
  void expectIsolatedPair(Vendor v, const std::string& env) {
    const std::vector<std::string> common{"--dds", std::string(vendorName(v)), "--domain",
                                          std::to_string(domain_), "--run-id", run_, "--topic",
                                          std::string(kClock.name), "--count", "5"};
    std::vector<std::string> read_args{"read"};
    read_args.insert(read_args.end(), common.begin(), common.end());
    std::vector<std::string> write_args{"write", "--go"};
    write_args.insert(write_args.end(), common.begin(), common.end());
    Child reader(probePath(), read_args, test_support::withEnv({env}));
    Child writer(probePath(), write_args, test_support::withEnv({env}));
    ParticipantOptions o;
    o.vendor = v;
    o.domain = domain_;
    o.run_id = run_;
    auto ours = Participant::open(o);
    auto r = ours->createReader(kClock);
    ASSERT_TRUE(expectLine(reader, "MATCHED", 20s));
    ASSERT_TRUE(expectLine(writer, "MATCHED", 5s));
    writer.writeLine("GO");
    ASSERT_TRUE(expectLine(reader, "OK 5", 20s));
    EXPECT_EQ(r->matchedWriters(), 0) << "our default participant matched the user-configured writer";
    msg::Clock c;
    EXPECT_FALSE(r->take(c, 100ms));
  }

  std::string name_;
  int domain_ = 0;
  std::string run_;
  std::string file_;
};

TEST_F(Overrides, CycloneDdsUriReplacesOurConfig) {
  // Loopback like ours, plus a domain tag: tagged participants ignore untagged ones.
  std::string peers;
  for (int i = 0; i < 10; ++i) {
    peers += fmt::format("<Peer address=\"127.0.0.1:{}\"/>", 7400 + 250 * domain_ + 10 + 2 * i);
  }
  writeFile(fmt::format(
      "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/>"
      "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
      "<ParticipantIndex>auto</ParticipantIndex><Peers>{}</Peers><Tag>user-config</Tag>"
      "</Discovery></Domain></CycloneDDS>",
      peers));
  expectIsolatedPair(Vendor::kCycloneDds, "CYCLONEDDS_URI=file://" + file_);
}

TEST_F(Overrides, FastRtpsDefaultProfilesFileReplacesOurTransport) {
  // Shared memory only: same-host Fast DDS peers meet, our UDP-only participant cannot.
  writeFile(R"(<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor><transport_id>shm_only</transport_id><type>SHM</type></transport_descriptor>
  </transport_descriptors>
  <participant profile_name="grapple_test_shm" is_default_profile="true">
    <rtps>
      <userTransports><transport_id>shm_only</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
)");
  expectIsolatedPair(Vendor::kFastDds, "FASTRTPS_DEFAULT_PROFILES_FILE=" + file_);
}

TEST(Vendors, UnknownNameListsValidOnes) {
  EXPECT_EQ(parseVendor("cyclonedds"), Vendor::kCycloneDds);
  EXPECT_EQ(parseVendor("fastdds"), Vendor::kFastDds);
  try {
    parseVendor("opendds");
    FAIL() << "no throw";
  } catch (const BusError& e) {
    EXPECT_STREQ(e.what(), "unknown DDS vendor 'opendds' (valid: cyclonedds, fastdds)");
  }
  ParticipantOptions o;
  o.domain = 233;
  EXPECT_THROW(Participant::open(o), BusError);
}

// A run id is a partition name: wildcards would join other runs ('*' every run on the domain).
TEST(RunIds, WildcardsAndOddCharactersAreRefusedByName) {
  for (const char* ok : {"", "run-7", "launch-123-4567", "a.b_c-D9"}) EXPECT_EQ(runIdProblem(ok), "") << ok;
  EXPECT_EQ(runIdProblem(std::string(kMaxRunIdLength, 'x')), "");
  EXPECT_NE(runIdProblem(std::string(kMaxRunIdLength + 1, 'x')).find("at most 128"), std::string::npos);
  for (const char* wild : {"*", "run?", "r[12]", "a\\b"}) {
    const std::string why = runIdProblem(wild);
    EXPECT_NE(why.find("partition wildcard"), std::string::npos) << wild << ": " << why;
    EXPECT_NE(why.find(std::string("run id '") + wild + "'"), std::string::npos) << why;
  }
  EXPECT_NE(runIdProblem("my run").find("' ' is not allowed"), std::string::npos);
  EXPECT_NE(runIdProblem("r\x01").find("byte 0x01"), std::string::npos);
  ParticipantOptions o;
  o.run_id = "*";
  try {
    Participant::open(o);
    FAIL() << "no throw";
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("run id '*'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace grapple::bus

namespace grapple::bus {
namespace {

std::string demoPath() { return std::string(GRAPPLE_BIN_DIR) + "/grapple-bus-demo"; }

// grapple-bus-demo: bad flags give one line on stderr and a non-zero exit.
TEST(Demo, BadFlagsGiveOneLineAndNonZeroExit) {
  for (const std::string flags : {"--dds nosuchdds --count 1", "--rate", "--count -3", "--bogus"}) {
    Child sh("/bin/sh", {"-c", demoPath() + " " + flags + " 2>&1"});
    std::vector<std::string> lines;
    while (auto line = sh.readLine(10s)) lines.push_back(*line);
    const std::optional<int> rc = sh.wait(10s);
    ASSERT_TRUE(rc.has_value()) << flags;
    EXPECT_NE(*rc, 0) << flags;
    ASSERT_EQ(lines.size(), 1u) << flags << "\n" << sh.transcript();
    EXPECT_EQ(lines[0].rfind("grapple-bus-demo: ", 0), 0u) << lines[0];
  }
  Child sh("/bin/sh", {"-c", demoPath() + " --dds nosuchdds --count 1 2>&1"});
  ASSERT_TRUE(expectLine(sh, "grapple-bus-demo: unknown DDS vendor 'nosuchdds' (valid: cyclonedds, fastdds)", 10s));
}

// grapple-bus-demo publishes a 7-joint sinusoid (q_j = 0.5 sin((0.5 + 0.1 j) t + j)), the clock
// and the mission status, for each vendor as the publisher.
TEST(Demo, PublishesSinusoidalRobotStateClockAndStatus) {
  for (Vendor v : {Vendor::kCycloneDds, Vendor::kFastDds}) {
    const std::string name = std::string("Demo.Publishes.") + std::string(vendorName(v));
    ParticipantOptions o;
    o.vendor = v == Vendor::kFastDds ? Vendor::kCycloneDds : Vendor::kFastDds;  // mixed pair
    o.domain = test_support::testDomain(name);
    o.run_id = test_support::testRunId(name);
    auto p = Participant::open(o);
    auto robot = p->createReader(kRobotState);
    auto clock = p->createReader(kClock);
    auto status = p->createReader(kMissionStatus);
    Child demo(demoPath(), {"--dds", std::string(vendorName(v)), "--domain", std::to_string(o.domain),
                            "--run-id", o.run_id, "--rate", "200", "--count", "100",
                            "--wait-readers", "1"});
    robot->requireMatch(1, 20s);
    msg::RobotState s;
    int got = 0;
    while (robot->take(s, 5s)) {
      ASSERT_EQ(s.q_rad.size(), 7u);
      const double t = static_cast<double>(s.header.step) / 200.0;
      EXPECT_DOUBLE_EQ(s.header.sim_time_s, t);
      for (int j = 0; j < 7; ++j) {
        EXPECT_NEAR(s.q_rad[j], 0.5 * std::sin((0.5 + 0.1 * j) * t + j), 1e-12);
      }
      if (++got == 1) continue;
      if (s.header.step == 99) break;
    }
    EXPECT_GE(got, 90) << vendorName(v);  // a few of the first may precede our side's match
    msg::Clock c;
    ASSERT_TRUE(clock->take(c, 5s));
    EXPECT_DOUBLE_EQ(c.dt_s, 1.0 / 200.0);
    msg::MissionStatus m;
    ASSERT_TRUE(status->take(m, 5s));
    EXPECT_EQ(m.phase, msg::Phase::kApproach);
    EXPECT_EQ(demo.wait(10s), 0);
  }
}

}  // namespace
}  // namespace grapple::bus

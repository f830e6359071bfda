// WaitSet conformance (bus.hpp): every test runs for the 4 (writer vendor, reader vendor) pairs,
// like conformance_test.cpp. The writers live in this process too, on a participant of the
// writer vendor (both vendors link into one binary), so a test decides exactly what is written
// when. Each test picks its own domain and run id.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "grapple/bus/bus.hpp"
#include "grapple/test_support/alloc_counter.hpp"
#include "grapple/test_support/test_ids.hpp"
#include "samples.hpp"
#include "vendor_pairs.hpp"

namespace grapple::bus {
namespace {

using namespace std::chrono_literals;
using testing::makeSample;
using Clock = std::chrono::steady_clock;
constexpr std::chrono::nanoseconds kPoll{0};

using testing::Pair;
using testing::pairName;

ReadySet only(std::initializer_list<int> indices) {
  ReadySet r;
  for (int i : indices) r.insert(i);
  return r;
}

class WaitSetConformance : public ::testing::TestWithParam<Pair> {
 protected:
  void SetUp() override {
    const std::string name = test_support::currentTestName();
    domain_ = test_support::testDomain(name);
    run_ = test_support::testRunId(name);
    writers_ = open(GetParam().writer, "waitset-writers");
    readers_ = open(GetParam().reader, "waitset-readers");
  }

  std::unique_ptr<Participant> open(Vendor v, const std::string& name) const {
    ParticipantOptions o;
    o.vendor = v;
    o.domain = domain_;
    o.run_id = run_;
    o.name = name;
    return Participant::open(o);
  }

  // Both sides matched (bus.hpp: the reader side must have matched before volatile writes).
  template <class W, class R>
  static void match(W& w, R& r) {
    w.requireMatch(1, 15s);
    r.requireMatch(1, 15s);
  }

  int domain_ = 0;
  std::string run_;
  std::unique_ptr<Participant> writers_;
  std::unique_ptr<Participant> readers_;
};

// Data on any one attached reader wakes wait(), which reports exactly the readers with data.
TEST_P(WaitSetConformance, WakesOnAnyAttachedReaderAndReportsWhich) {
  auto robot_r = readers_->createReader(kRobotState);
  auto target_r = readers_->createReader(kTargetState);
  auto event_r = readers_->createReader(kContactEvent);
  auto robot_w = writers_->createWriter(kRobotState);
  auto target_w = writers_->createWriter(kTargetState);
  auto event_w = writers_->createWriter(kContactEvent);
  match(*robot_w, *robot_r);
  match(*target_w, *target_r);
  match(*event_w, *event_r);
  auto ws = readers_->createWaitSet();
  ASSERT_EQ(ws->attach(*robot_r), 0);
  ASSERT_EQ(ws->attach(*target_r), 1);
  ASSERT_EQ(ws->attach(*event_r), 2);
  EXPECT_EQ(ws->size(), 3);
  EXPECT_TRUE(ws->wait(50ms).empty());

  target_w->write(makeSample<msg::TargetState>(1, 7));
  EXPECT_EQ(ws->wait(15s), only({1}));
  msg::TargetState ts;
  ASSERT_TRUE(target_r->take(ts, kPoll));
  EXPECT_EQ(ts, makeSample<msg::TargetState>(1, 7));

  event_w->write(makeSample<msg::ContactEvent>(2, 7));
  EXPECT_EQ(ws->wait(15s), only({2}));
  msg::ContactEvent ce;
  ASSERT_TRUE(event_r->take(ce, kPoll));
  EXPECT_EQ(ce, makeSample<msg::ContactEvent>(2, 7));

  // Two inputs of one step: wait until both are in, taking each as it comes.
  robot_w->write(makeSample<msg::RobotState>(3, 7));
  target_w->write(makeSample<msg::TargetState>(4, 7));
  msg::RobotState rs;
  bool have_rs = false, have_ts = false;
  const Clock::time_point deadline = Clock::now() + 15s;
  while (!(have_rs && have_ts)) {
    const ReadySet r = ws->waitUntil(deadline);
    ASSERT_FALSE(r.empty()) << "deadline passed; robot " << have_rs << ", target " << have_ts;
    EXPECT_FALSE(r.contains(2)) << "event reader reported without an event";
    if (r.contains(0)) {
      ASSERT_FALSE(have_rs) << "robot reader reported again after take() drained it";
      ASSERT_TRUE(robot_r->take(rs, kPoll));
      have_rs = true;
    }
    if (r.contains(1)) {
      ASSERT_FALSE(have_ts) << "target reader reported again after take() drained it";
      ASSERT_TRUE(target_r->take(ts, kPoll));
      have_ts = true;
    }
  }
  EXPECT_EQ(rs, makeSample<msg::RobotState>(3, 7));
  EXPECT_EQ(ts, makeSample<msg::TargetState>(4, 7));
  EXPECT_TRUE(ws->wait(50ms).empty());
}

// Nothing written: wait() returns an empty set, and not before the deadline; a deadline in the
// past polls; an empty wait-set just waits out its deadline.
TEST_P(WaitSetConformance, TimesOutWhenNothingComes) {
  auto robot_r = readers_->createReader(kRobotState);
  auto target_r = readers_->createReader(kTargetState);
  auto robot_w = writers_->createWriter(kRobotState);
  match(*robot_w, *robot_r);
  auto ws = readers_->createWaitSet();
  ws->attach(*robot_r);
  ws->attach(*target_r);
  const Clock::time_point t0 = Clock::now();
  EXPECT_TRUE(ws->wait(200ms).empty());
  EXPECT_GE(Clock::now() - t0, 200ms);
  EXPECT_TRUE(ws->waitUntil(Clock::now() - 1s).empty());
  auto none = readers_->createWaitSet();
  EXPECT_EQ(none->size(), 0);
  const Clock::time_point t1 = Clock::now();
  EXPECT_TRUE(none->wait(50ms).empty());
  EXPECT_GE(Clock::now() - t1, 50ms);
}

// Level-triggered: a reader with several samples stays ready until take() has drained it, one
// take per wake is enough to get every sample in order; drained, wait() times out.
TEST_P(WaitSetConformance, StaysReadyUntilDrainedAndLosesNothing) {
  auto robot_r = readers_->createReader(kRobotState);
  auto target_r = readers_->createReader(kTargetState);
  auto robot_w = writers_->createWriter(kRobotState);
  match(*robot_w, *robot_r);
  auto ws = readers_->createWaitSet();
  ws->attach(*target_r);
  ASSERT_EQ(ws->attach(*robot_r), 1);
  for (std::uint64_t i = 0; i < 5; ++i) robot_w->write(makeSample<msg::RobotState>(i, 7));
  msg::RobotState s;
  for (std::uint64_t i = 0; i < 5; ++i) {
    ASSERT_EQ(ws->wait(15s), only({1})) << "sample " << i;
    ASSERT_TRUE(robot_r->take(s, kPoll)) << "sample " << i;
    EXPECT_EQ(s, makeSample<msg::RobotState>(i, 7));
  }
  EXPECT_TRUE(ws->wait(100ms).empty());
  EXPECT_FALSE(robot_r->take(s, kPoll));
}

// A lockstep consumer of 2,000 steps, each needing robot_state k and target_state k, against a
// producer that runs ahead in another thread (keep-all): every sample arrives, in order.
TEST_P(WaitSetConformance, LockstepOverTwoTopicsLosesNoSample) {
  static constexpr std::uint64_t kSteps = 2000;
  auto robot_r = readers_->createReader(kRobotState);
  auto target_r = readers_->createReader(kTargetState);
  auto robot_w = writers_->createWriter(kRobotState);
  auto target_w = writers_->createWriter(kTargetState);
  match(*robot_w, *robot_r);
  match(*target_w, *target_r);
  auto ws = readers_->createWaitSet();
  const int rs_i = ws->attach(*robot_r);
  const int ts_i = ws->attach(*target_r);
  std::thread producer([&] {
    for (std::uint64_t k = 0; k < kSteps; ++k) {
      robot_w->write(makeSample<msg::RobotState>(k, 7));
      target_w->write(makeSample<msg::TargetState>(k, 7));
    }
  });
  msg::RobotState rs;
  msg::TargetState ts;
  std::uint64_t wakes = 0;
  for (std::uint64_t k = 0; k < kSteps; ++k) {
    bool have_rs = false, have_ts = false;
    const Clock::time_point deadline = Clock::now() + 15s;
    while (!(have_rs && have_ts)) {
      const ReadySet r = ws->waitUntil(deadline);
      ++wakes;
      if (r.empty()) break;
      if (!have_rs && r.contains(rs_i)) have_rs = robot_r->take(rs, kPoll);
      if (!have_ts && r.contains(ts_i)) have_ts = target_r->take(ts, kPoll);
    }
    ASSERT_TRUE(have_rs && have_ts) << "step " << k << ": robot " << have_rs << ", target " << have_ts;
    ASSERT_EQ(rs.header.seq, k);
    ASSERT_EQ(ts.header.seq, k);
  }
  producer.join();
  EXPECT_EQ(rs, makeSample<msg::RobotState>(kSteps - 1, 7));
  EXPECT_EQ(ts, makeSample<msg::TargetState>(kSteps - 1, 7));
  EXPECT_TRUE(ws->wait(50ms).empty()) << "after " << wakes << " wakes";
}

// After take() drained everything wait() sleeps to its deadline, also when the writer then
// leaves with its participant (an instance-state change is not a sample and never makes a reader ready).
TEST_P(WaitSetConformance, NoSpuriousWakeAfterDrainOrWhenWriterLeaves) {
  auto robot_r = readers_->createReader(kRobotState);
  auto robot_w = writers_->createWriter(kRobotState);
  match(*robot_w, *robot_r);
  auto ws = readers_->createWaitSet();
  ws->attach(*robot_r);
  for (std::uint64_t i = 0; i < 3; ++i) robot_w->write(makeSample<msg::RobotState>(i, 7));
  msg::RobotState s;
  std::uint64_t got = 0;
  const Clock::time_point deadline = Clock::now() + 15s;
  while (got < 3 && !ws->waitUntil(deadline).empty()) {
    while (robot_r->take(s, kPoll)) EXPECT_EQ(s.header.seq, got++);
  }
  ASSERT_EQ(got, 3u);
  EXPECT_TRUE(ws->wait(100ms).empty());

  // A Fast DDS 2.9 reader notices a Cyclone writer leaving only when the Cyclone participant's
  // lease (10 s) runs out (bus/README.md, known limits): not worth 10 s of this test.
  if (GetParam().writer == Vendor::kCycloneDds && GetParam().reader == Vendor::kFastDds) return;
  robot_w.reset();
  for (const Clock::time_point gone = Clock::now() + 15s;
       robot_r->matchedWriters() > 0 && Clock::now() < gone;) {
    std::this_thread::sleep_for(10ms);  // test-side wait for discovery, not the bus's
  }
  ASSERT_EQ(robot_r->matchedWriters(), 0);
  EXPECT_TRUE(ws->wait(300ms).empty());
  EXPECT_TRUE(ws->wait(10ms).empty());
  EXPECT_FALSE(robot_r->take(s, kPoll));
}

// wait() allocates nothing: with samples waiting, polls in a row allocate nothing (the vendors'
// own threads allocate now and then, so some run of polls must be clean, not every one).
TEST_P(WaitSetConformance, WaitAllocatesNothing) {
  auto robot_r = readers_->createReader(kRobotState);
  auto target_r = readers_->createReader(kTargetState);
  auto robot_w = writers_->createWriter(kRobotState);
  auto target_w = writers_->createWriter(kTargetState);
  match(*robot_w, *robot_r);
  match(*target_w, *target_r);
  auto ws = readers_->createWaitSet();
  ws->attach(*robot_r);
  ws->attach(*target_r);
  robot_w->write(makeSample<msg::RobotState>(0, 7));
  target_w->write(makeSample<msg::TargetState>(0, 7));
  for (const Clock::time_point deadline = Clock::now() + 15s;
       ws->waitUntil(deadline).count() < 2 && Clock::now() < deadline;) {
    std::this_thread::sleep_for(1ms);  // one is in: give the other time (test side only)
  }
  ASSERT_EQ(ws->wait(kPoll), only({0, 1}));
  long fewest = -1;
  for (int run = 0; run < 50 && fewest != 0; ++run) {
    const long before = test_support::allocationCount();
    for (int i = 0; i < 20; ++i) ws->wait(kPoll);
    const long n = test_support::allocationCount() - before;
    if (fewest < 0 || n < fewest) fewest = n;
  }
  EXPECT_EQ(fewest, 0);
  EXPECT_EQ(ws->wait(kPoll), only({0, 1}));  // polling took nothing
}

INSTANTIATE_TEST_SUITE_P(VendorPairs, WaitSetConformance,
                         ::testing::Values(Pair{Vendor::kCycloneDds, Vendor::kCycloneDds},
                                           Pair{Vendor::kFastDds, Vendor::kFastDds},
                                           Pair{Vendor::kCycloneDds, Vendor::kFastDds},
                                           Pair{Vendor::kFastDds, Vendor::kCycloneDds}),
                         pairName);

// One vendor per wait-set: a reader of the other vendor is refused with a clear error, and so
// is a reader attached twice.
TEST(WaitSet, RefusesReaderOfOtherVendorAndDuplicates) {
  for (Vendor v : {Vendor::kCycloneDds, Vendor::kFastDds}) {
    const Vendor other = v == Vendor::kFastDds ? Vendor::kCycloneDds : Vendor::kFastDds;
    const std::string name = test_support::currentTestName() + "." + std::string(vendorName(v));
    ParticipantOptions o;
    o.domain = test_support::testDomain(name);
    o.run_id = test_support::testRunId(name);
    o.vendor = v;
    auto mine = Participant::open(o);
    o.vendor = other;
    auto theirs = Participant::open(o);
    auto r = mine->createReader(kClock);
    auto foreign = theirs->createReader(kClock);
    auto ws = mine->createWaitSet();
    EXPECT_EQ(ws->attach(*r), 0);
    try {
      ws->attach(*foreign);
      FAIL() << "attached a " << vendorName(other) << " reader to a " << vendorName(v) << " wait-set";
    } catch (const BusError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("one vendor per wait-set"), std::string::npos) << what;
      EXPECT_NE(what.find(std::string(vendorName(other))), std::string::npos) << what;
    }
    EXPECT_THROW(ws->attach(*r), BusError);
    EXPECT_EQ(ws->size(), 1);
  }
}

}  // namespace
}  // namespace grapple::bus

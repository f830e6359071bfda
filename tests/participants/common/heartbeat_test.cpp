// participant::Heartbeat (heartbeat.hpp) on the bus: at most one beat a period however often the
// loop calls beat(), numbered from 1, naming the participant, its host and pid and the newest
// step; the destructor's last beat says `leaving`. Both vendors: the launcher reads it on any.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "grapple/bus/bus.hpp"
#include "grapple/participant/heartbeat.hpp"
#include "grapple/test_support/test_ids.hpp"

namespace {

namespace bus = grapple::bus;
namespace ts = grapple::test_support;
using namespace std::chrono_literals;

class HeartbeatOnTheBus : public ::testing::TestWithParam<bus::Vendor> {
 protected:
  // This test's vendor, domain and run id.
  static bus::ParticipantOptions options(const std::string& test) {
    const std::string name = test + "-" + std::string(bus::vendorName(GetParam()));
    bus::ParticipantOptions po;
    po.vendor = GetParam();
    po.domain = ts::testDomain(name, 100, 100);
    po.run_id = ts::testRunId(name, "hb-");
    return po;
  }
};

TEST_P(HeartbeatOnTheBus, OneBeatAPeriodNumberedAndALastOneOnLeaving) {
  bus::ParticipantOptions po = options("heartbeat");
  po.name = "launch";
  auto watcher = bus::Participant::open(po);
  auto r = watcher->createReader(bus::kHeartbeat);
  po.name = "controller";
  auto p = bus::Participant::open(po);
  std::vector<grapple::msg::Heartbeat> got;
  {
    // A period far longer than this test: every beat() after the first is within it.
    grapple::participant::Heartbeat hb(*p, "controller", 600.0);
    ASSERT_TRUE(r->waitForMatch(1, 10s)) << r->describe();
    ASSERT_TRUE(hb.waitForReaders(1, 10s));
    hb.step(41, 0.41);
    for (int i = 0; i < 1000; ++i) hb.beat();
    grapple::msg::Heartbeat b;
    ASSERT_TRUE(r->take(b, 5s)) << "the first beat() publishes at once";
    got.push_back(b);
  }
  grapple::msg::Heartbeat b;
  while (r->take(b, 2s)) got.push_back(b);
  ASSERT_EQ(got.size(), 2u) << "one beat for 1000 calls within the period, then the leaving one";
  EXPECT_EQ(got[0].beat, 1u);
  EXPECT_EQ(got[0].name, "controller");
  EXPECT_EQ(got[0].pid, static_cast<std::uint32_t>(getpid()));
  EXPECT_FALSE(got[0].host.empty());
  EXPECT_EQ(got[0].header.step, 41u);
  EXPECT_DOUBLE_EQ(got[0].header.sim_time_s, 0.41);
  EXPECT_DOUBLE_EQ(got[0].period_s, 600.0);
  EXPECT_FALSE(got[0].leaving);
  EXPECT_EQ(got[1].beat, 2u);
  EXPECT_TRUE(got[1].leaving);
}

TEST_P(HeartbeatOnTheBus, BeatsAgainOnceAPeriodHasPassed) {
  const bus::ParticipantOptions po = options("heartbeat-period");
  auto watcher = bus::Participant::open(po);
  auto r = watcher->createReader(bus::kHeartbeat);
  auto p = bus::Participant::open(po);
  grapple::participant::Heartbeat hb(*p, "plant", 0.05);
  ASSERT_TRUE(r->waitForMatch(1, 10s));
  ASSERT_TRUE(hb.waitForReaders(1, 10s));
  hb.beat();
  std::this_thread::sleep_for(60ms);
  hb.beat();
  grapple::msg::Heartbeat b1, b2;
  ASSERT_TRUE(r->take(b1, 5s));
  ASSERT_TRUE(r->take(b2, 5s));
  EXPECT_EQ(b1.beat + 1, b2.beat);
  EXPECT_EQ(b2.name, "plant");
}

INSTANTIATE_TEST_SUITE_P(Vendors, HeartbeatOnTheBus, ::testing::Values(bus::Vendor::kCycloneDds, bus::Vendor::kFastDds),
                         [](const auto& i) { return std::string(bus::vendorName(i.param)); });

}  // namespace

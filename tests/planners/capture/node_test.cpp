// grapple-capture-planner, multi-process: the planner and a fake state publisher as child
// processes (own domain and run id; killed when the test ends or fails), the test as reader.
// The plan arrives, matches the planner library on the same problem, a late-joining reader
// still gets it (transient local), and a displaced target triggers a re-plan with a new id.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "grapple/bus/bus.hpp"
#include "grapple/test_support/child_process.hpp"
#include "grapple/test_support/test_ids.hpp"
#include "grapple/capture/from_scenario.hpp"
#include "grapple/scenario/scenario.hpp"

namespace {

using namespace grapple;
using namespace std::chrono_literals;

using Child = test_support::ChildProcess;

struct Vendors {
  const char* planner;
  const char* others;
};

class CapturePlannerNode : public ::testing::TestWithParam<Vendors> {};

const std::string kScenario = GRAPPLE_SOURCE_DIR "/scenarios/zhang3dof.yaml";

// pid + "-" + test name, for run ids and log names.
std::string tag() { return test_support::testRunId(test_support::currentTestName(), ""); }
int domainId() { return test_support::testDomain(test_support::currentTestName(), 40, 150); }

TEST_P(CapturePlannerNode, PublishesLatchesAndReplans) {
  const Vendors v = GetParam();
  const int domain = domainId();
  const std::string run_id = "capture-test-" + tag();
  const std::string bin = GRAPPLE_BIN_DIR;

  bus::ParticipantOptions po;
  po.vendor = bus::parseVendor(v.others);
  po.domain = domain;
  po.run_id = run_id;
  po.name = "test";
  auto participant = bus::Participant::open(po);
  auto reader = participant->createReader(bus::kCapturePlan);

  Child planner(bin + "/grapple-capture-planner",
                {"--scenario", kScenario, "--dds", v.planner, "--domain", std::to_string(domain), "--run-id", run_id,
                 "--wait-s", "60", "--realtime", "1"},
                test_support::logFile("/tmp/grapple-capture-planner-" + run_id + ".log"));
  // 4 s of sim time, target displaced by 0.1 m from 2 s on (the planner checks at 1 Hz sim).
  Child fake(bin + "/grapple-capture-fake-states",
             {"--scenario", kScenario, "--dds", v.others, "--domain", std::to_string(domain), "--run-id", run_id,
              "--dt-s", "0.05", "--rate", "40", "--duration-s", "4", "--target-jump-at-s", "2", "--target-jump-m", "0.1"},
             test_support::logFile("/tmp/grapple-capture-fake-" + run_id + ".log"));

  msg::CapturePlan plan;
  ASSERT_TRUE(reader->take(plan, 60s)) << "no plan; planner:\n" << planner.output() << "\nfake:\n" << fake.output();
  EXPECT_EQ(plan.plan_id, 1u);
  EXPECT_EQ(plan.header.writer_id, "capture-planner");
  // It answers the first state pair it got (volatile states: which one depends on discovery).
  const double t_first = plan.header.sim_time_s;
  EXPECT_LT(t_first, 2.0);
  EXPECT_EQ(plan.joint_count, 3u);
  const std::size_t N = plan.t_s.size();
  ASSERT_GT(N, 100u);
  EXPECT_EQ(plan.q_rad.size(), 3 * N);
  EXPECT_EQ(plan.qd_rad_s.size(), 3 * N);
  EXPECT_EQ(plan.qdd_rad_s2.size(), 3 * N);
  EXPECT_NEAR(plan.capture_time_s, t_first + 180.0, 1e-9);
  EXPECT_NEAR(plan.t_s.front(), t_first, 1e-9);
  EXPECT_NEAR(plan.t_s.back(), plan.capture_time_s, 1e-9);

  // The same problem through the library (robot at its initial state, the true target
  // propagated to t_first as the fake does): the node's conversions lose nothing.
  const scenario::Scenario sc = scenario::loadScenario(kScenario);
  capture::Problem p = capture::problemFromScenario(sc);
  capture::TargetMotionState t0 = p.target;
  p.target = capture::propagateTorqueFree(t0, sc.target.truth.I_kgm2, t_first);
  p.start_time_s = t_first;
  p.capture_time_s = t_first + 180.0;
  const capture::PlanResult lib = capture::plan(p, capture::optionsFromScenario(sc));
  EXPECT_NEAR(plan.predicted_iem_kg, lib.optimized.iem_kg, 1e-9);
  EXPECT_NEAR(plan.baseline_iem_kg, lib.baseline.iem_kg, 1e-9);
  EXPECT_NEAR(plan.predicted_fmax_N, lib.optimized.fmax_n, 1e-6);
  ASSERT_EQ(plan.capture_q_rad.size(), 3u);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(plan.capture_q_rad[static_cast<std::size_t>(j)], lib.optimized.capture_q_rad[j], 1e-9);
    EXPECT_NEAR(plan.q_rad[3 * (N - 1) + static_cast<std::size_t>(j)], lib.optimized.capture_q_rad[j], 1e-9);
  }
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(plan.capture_grasp_pose_I.position_m[static_cast<std::size_t>(i)], lib.grasp_pose_I.translation()[i], 1e-9);
  EXPECT_LT(plan.predicted_iem_kg, 0.25 * plan.baseline_iem_kg);

  // Re-plan: the target jumped 0.1 m along x at 2 s of sim time -> plan 2, same capture time,
  // grasp point 0.1 m further along x.
  msg::CapturePlan second;
  ASSERT_TRUE(reader->take(second, 60s)) << "no re-plan; planner:\n" << planner.output();
  EXPECT_EQ(second.plan_id, 2u);
  EXPECT_DOUBLE_EQ(second.capture_time_s, plan.capture_time_s);
  EXPECT_GE(second.header.sim_time_s, 2.0);
  EXPECT_NEAR(second.capture_grasp_pose_I.position_m[0] - plan.capture_grasp_pose_I.position_m[0], 0.1, 1e-9);
  EXPECT_NEAR(second.capture_grasp_pose_I.position_m[1], plan.capture_grasp_pose_I.position_m[1], 1e-9);
  EXPECT_EQ(fake.wait(30s), 0) << fake.output();

  // A late joiner still gets the latest plan (transient local, keep-last 1).
  auto late_participant = bus::Participant::open(po);
  auto late = late_participant->createReader(bus::kCapturePlan);
  msg::CapturePlan latched;
  ASSERT_TRUE(late->take(latched, 30s)) << "late joiner got nothing; planner:\n" << planner.output();
  EXPECT_EQ(latched.plan_id, 2u);
  EXPECT_EQ(latched, second);
  EXPECT_FALSE(reader->take(plan, 500ms)) << "unexpected third plan " << plan.plan_id;

  planner.terminate();
  EXPECT_EQ(planner.wait(20s), 0) << planner.output();
}

// A robot that does not follow the plan (the fake holds it at rest): once the path has moved
// more than replan_ee_error_m (2 cm, about 19.5 s into zhang3dof's quintic line) the planner
// re-plans from where the robot is, for the same capture time. In real time (lockstep flies only
// the plan of step 0, and its planner reads grapple/initial_state alone).
TEST(CapturePlannerNodeTracking, EndEffectorOffThePathReplans) {
  const int domain = domainId();
  const std::string run_id = "capture-test-ee-" + tag();
  const std::string bin = GRAPPLE_BIN_DIR;
  bus::ParticipantOptions po;
  po.vendor = bus::Vendor::kCycloneDds;
  po.domain = domain;
  po.run_id = run_id;
  po.name = "test";
  auto participant = bus::Participant::open(po);
  auto reader = participant->createReader(bus::kCapturePlan);
  Child planner(bin + "/grapple-capture-planner",
                {"--scenario", kScenario, "--dds", "cyclonedds", "--domain", std::to_string(domain), "--run-id", run_id,
                 "--realtime", "5"},
                test_support::logFile("/tmp/grapple-capture-planner-" + run_id + ".log"));
  Child fake(bin + "/grapple-capture-fake-states",
             {"--scenario", kScenario, "--dds", "cyclonedds", "--domain", std::to_string(domain), "--run-id", run_id,
              "--dt-s", "0.1", "--rate", "50", "--duration-s", "25"},
             test_support::logFile("/tmp/grapple-capture-fake-" + run_id + ".log"));
  msg::CapturePlan first, second;
  ASSERT_TRUE(reader->take(first, 60s)) << planner.output() << fake.output();
  ASSERT_TRUE(reader->take(second, 60s)) << "no re-plan:\n" << planner.output();
  EXPECT_EQ(second.plan_id, 2u);
  EXPECT_DOUBLE_EQ(second.capture_time_s, first.capture_time_s);
  EXPECT_GT(second.header.sim_time_s, 15.0);
  EXPECT_LT(second.header.sim_time_s, 25.0);
  // The planner logs the reason right after publishing: give the line a moment to land.
  bool logged = false;
  for (int i = 0; i < 100 && !logged; ++i) {
    logged = planner.output().find("ee off the path") != std::string::npos;
    if (!logged) std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(logged) << planner.output();
  // It starts from the robot as it is (held at the initial joints).
  const scenario::Scenario sc = scenario::loadScenario(kScenario);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(second.q_rad[static_cast<std::size_t>(j)], sc.robot.theta0_rad[j], 1e-12);
  EXPECT_EQ(fake.wait(60s), 0) << fake.output();
}

INSTANTIATE_TEST_SUITE_P(Vendors, CapturePlannerNode,
                         ::testing::Values(Vendors{"cyclonedds", "cyclonedds"}, Vendors{"fastdds", "fastdds"},
                                           Vendors{"cyclonedds", "fastdds"}),
                         [](const ::testing::TestParamInfo<Vendors>& i) {
                           return std::string(i.param.planner) + "_" + i.param.others;
                         });

}  // namespace

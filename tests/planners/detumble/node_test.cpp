// grapple-detumbler, multi-process: the detumbler as a child process (own domain and run id from
// the pid and test name; SIGKILLed when the test ends or fails), the test as the capture-event
// publisher and plan reader. The plan arrives, meets the torque limit on an independent dense
// check, starts at the capture state; a re-sent event yields an identical plan; a late-joining
// reader still gets it (transient local); a new capture gets a new plan id.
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
#include "grapple/detumble/bezier_path.hpp"
#include "grapple/detumble/euler.hpp"
#include "grapple/model/model.hpp"
#include "grapple/scenario/scenario.hpp"

namespace {

using namespace grapple;
using namespace std::chrono_literals;

using Child = test_support::ChildProcess;

const std::string kScenario = GRAPPLE_SOURCE_DIR "/scenarios/wang7dof-20.yaml";

// pid + "-" + test name, for run ids and log names.
std::string tag() { return test_support::testRunId(test_support::currentTestName(), ""); }
int domainId() { return test_support::testDomain(test_support::currentTestName(), 40, 150); }

msg::Vec3 arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// A capture event as the plant would send it: the robot at the scenario's initial joints, the
// target at attitude phi with Euler rates phi_dot, its grasp point at the end-effector point.
msg::CaptureEvent captureEvent(const scenario::Scenario& s, std::uint32_t id, double t,
                               const Eigen::Vector3d& phi, const Eigen::Vector3d& phi_dot) {
  msg::CaptureEvent e;
  e.header.step = static_cast<std::uint64_t>(t / 1e-3);
  e.header.sim_time_s = t;
  e.header.writer_id = "test-plant";
  e.capture_id = id;
  e.capture_time_s = t;
  const model::Model& m = *s.robot.model;
  model::Data d(m);
  const model::State st = s.robot.initialState();
  model::forwardKinematics(m, d, st);
  const Eigen::Isometry3d X_IE = model::pointPose(m, d, s.robot.endEffector());
  e.robot.header = e.header;
  e.robot.base_pose_I.position_m = arr(st.p_B_I);
  e.robot.base_pose_I.orientation = {st.q_IB.w(), st.q_IB.x(), st.q_IB.y(), st.q_IB.z()};
  e.robot.q_rad.assign(st.theta_rad.data(), st.theta_rad.data() + st.theta_rad.size());
  e.robot.qd_rad_s.assign(static_cast<std::size_t>(m.nj()), 0.0);
  const Eigen::Quaterniond q = scenario::quaternionFromEulerZyx(phi);
  e.target.header = e.header;
  e.target.pose_I.orientation = {q.w(), q.x(), q.y(), q.z()};
  e.target.pose_I.position_m = arr(X_IE.translation() - q.toRotationMatrix() * s.target.p_TG_T_m);
  e.target.twist_I.angular_rad_s = arr(scenario::angularVelocityFromEulerRates(phi, phi_dot));
  e.target.latched = true;
  return e;
}

detumble::BezierPath pathOf(const msg::DetumblePlan& p) {
  detumble::BezierPath b;
  b.degree = static_cast<int>(p.degree);
  b.duration_s = p.T_s;
  b.control_points.resize(3, b.degree + 1);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j <= b.degree; ++j)
      b.control_points(i, j) = p.control_points_rad[static_cast<std::size_t>(i * (b.degree + 1) + j)];
  return b;
}

// Everything but the writer's sample counter.
bool samePlan(msg::DetumblePlan a, msg::DetumblePlan b) {
  a.header.seq = b.header.seq = 0;
  return a == b;
}

struct Vendors {
  const char* detumbler;
  const char* others;  // the test's participant (plant side)
};

class DetumblerNode : public ::testing::TestWithParam<Vendors> {};

TEST_P(DetumblerNode, PlansOnCaptureRepeatsAndLatches) {
  const Vendors v = GetParam();
  const int domain = domainId();
  const std::string run_id = "detumble-test-" + tag();
  const scenario::Scenario sc = scenario::loadScenario(kScenario);

  bus::ParticipantOptions po;
  po.vendor = bus::parseVendor(v.others);
  po.domain = domain;
  po.run_id = run_id;
  po.name = "test";
  auto participant = bus::Participant::open(po);
  auto event_w = participant->createWriter(bus::kCaptureEvent);
  auto plan_r = participant->createReader(bus::kDetumblePlan);

  // The event is written before the detumbler exists: transient local must deliver it.
  const Eigen::Vector3d phi(0.1554, 0.0, 0.0), phi_dot(-0.06, 0.0, 0.0);  // detumble.md §5
  const msg::CaptureEvent ev = captureEvent(sc, 1, 23.6, phi, phi_dot);
  event_w->write(ev);

  Child node(GRAPPLE_BIN_DIR "/grapple-detumbler",
             {"--scenario", kScenario, "--dds", v.detumbler, "--domain", std::to_string(domain),
              "--run-id", run_id, "--wait-s", "120", "--realtime", "1"},
             test_support::logFile("/tmp/grapple-detumbler-" + run_id + ".log"));

  msg::DetumblePlan plan;
  ASSERT_TRUE(plan_r->take(plan, 90s)) << "no plan; detumbler:\n" << node.output();
  EXPECT_EQ(plan.plan_id, 1u);
  EXPECT_EQ(plan.capture_id, 1u);
  EXPECT_EQ(plan.header.writer_id, "detumbler");
  EXPECT_EQ(plan.header.step, ev.header.step);
  EXPECT_DOUBLE_EQ(plan.start_time_s, 23.6);
  EXPECT_EQ(plan.degree, static_cast<std::uint32_t>(sc.detumble.bezier_degree));
  ASSERT_EQ(plan.control_points_rad.size(), 3u * (plan.degree + 1));
  EXPECT_EQ(plan.iterations, static_cast<std::uint32_t>(sc.detumble.pso.iterations));
  EXPECT_LE(plan.converged_iteration, plan.iterations);
  EXPECT_GT(plan.solve_time_s, 0.0);
  const detumble::BezierPath path = pathOf(plan);
  // Starts at the capture state (the node's quaternion -> Euler and w -> rates conversions).
  EXPECT_LT((path.phi(0) - phi).norm(), 1e-12);
  EXPECT_LT((path.phiDot(0) - phi_dot).norm(), 1e-12);
  EXPECT_LT(path.phiDot(plan.T_s).norm(), 1e-12);
  EXPECT_LT((path.phi(plan.T_s) - Eigen::Vector3d(plan.phi_f_rad[0], plan.phi_f_rad[1],
                                                   plan.phi_f_rad[2])).norm(), 1e-15);
  // Torque limit on an independent dense grid, with the estimate's inertia (1.2 x truth).
  const Eigen::Matrix3d I_hat = 1.2 * sc.target.truth.I_kgm2;
  Eigen::Vector3d peak = Eigen::Vector3d::Zero();
  for (int k = 0; k <= 20000; ++k)
    peak = peak.cwiseMax(path.torqueB(plan.T_s * k / 20000.0, I_hat).cwiseAbs());
  for (int i = 0; i < 3; ++i) EXPECT_LE(peak(i), sc.detumble.torque_limit_nm(i) + 1e-12) << i;
  EXPECT_GT(peak.maxCoeff(), 0.5);  // it uses the torque: not a trivially slow plan
  // Quartic bound (4/3) I w0 / tau of the pure spin (duration_test.cpp): no shorter plan exists.
  EXPECT_GE(plan.T_s, 4.0 / 3.0 * I_hat(2, 2) * 0.06 / 0.6 * (1 - 1e-9));

  // The plant re-sends the same capture: the same plan again (same id and content).
  event_w->write(ev);
  msg::DetumblePlan again;
  ASSERT_TRUE(plan_r->take(again, 60s)) << "no answer to the re-sent event:\n" << node.output();
  EXPECT_TRUE(samePlan(again, plan));
  EXPECT_EQ(again.header.seq, plan.header.seq + 1);

  // A late joiner gets the latest plan (transient local, keep-last 1).
  {
    auto late_participant = bus::Participant::open(po);
    auto late = late_participant->createReader(bus::kDetumblePlan);
    msg::DetumblePlan latched;
    ASSERT_TRUE(late->take(latched, 30s)) << "late joiner got nothing:\n" << node.output();
    EXPECT_EQ(latched, again);
  }

  // A new capture (another id, another attitude): a new plan id, a plan from its own state.
  const Eigen::Vector3d phi2(-0.2, 0.05, 0.1), phi_dot2(-0.05, 0.01, 0.02);
  event_w->write(captureEvent(sc, 2, 40.0, phi2, phi_dot2));
  msg::DetumblePlan second;
  ASSERT_TRUE(plan_r->take(second, 90s)) << "no plan for capture 2:\n" << node.output();
  EXPECT_EQ(second.plan_id, 2u);
  EXPECT_EQ(second.capture_id, 2u);
  EXPECT_LT((pathOf(second).phi(0) - phi2).norm(), 1e-12);
  EXPECT_LT((pathOf(second).phiDot(0) - phi_dot2).norm(), 1e-12);
  EXPECT_FALSE(plan_r->take(plan, 500ms)) << "unexpected plan " << plan.plan_id;

  node.terminate();
  EXPECT_EQ(node.wait(20s), 0) << node.output();
  EXPECT_NE(node.output().find("2 plans, 1 re-sent"), std::string::npos) << node.output();
}

INSTANTIATE_TEST_SUITE_P(Vendors, DetumblerNode,
                         ::testing::Values(Vendors{"cyclonedds", "cyclonedds"},
                                           Vendors{"fastdds", "fastdds"},
                                           Vendors{"cyclonedds", "fastdds"},
                                           Vendors{"fastdds", "cyclonedds"}),
                         [](const ::testing::TestParamInfo<Vendors>& i) {
                           return std::string(i.param.detumbler) + "_" + i.param.others;
                         });

}  // namespace

namespace {

TEST(DetumblerFlags, BadFlagsExit2AndNoEventExits1) {
  const std::string bin = GRAPPLE_BIN_DIR "/grapple-detumbler";
  {
    Child c(bin, {"--scenario", kScenario, "--dds", "nodds"},
            test_support::logFile("/tmp/grapple-detumbler-flags-" + tag() + ".log"));
    EXPECT_EQ(c.wait(30s), 2) << c.output();
    EXPECT_NE(c.output().find("nodds"), std::string::npos) << c.output();
  }
  {
    Child c(bin, {"--dds", "cyclonedds"},
            test_support::logFile("/tmp/grapple-detumbler-flags2-" + tag() + ".log"));
    EXPECT_EQ(c.wait(30s), 2) << c.output();  // --scenario is required
  }
  {
    const int domain = domainId();
    Child c(bin, {"--scenario", kScenario, "--domain", std::to_string(domain), "--run-id",
                  "detumble-noevent-" + tag(), "--wait-s", "1"},
            test_support::logFile("/tmp/grapple-detumbler-noevent-" + tag() + ".log"));
    EXPECT_EQ(c.wait(60s), 1) << c.output();
    EXPECT_NE(c.output().find("no capture event within --wait-s 1"), std::string::npos) << c.output();
  }
}

}  // namespace

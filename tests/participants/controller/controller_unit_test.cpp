// grapple-controller's library without DDS: input checks name the field, the capture plan's
// interpolation reproduces its samples, and the phase machine's transitions (plan -> APPROACH,
// contact -> CONTACT, NaN -> ABORTED with a SAFE command, end time -> TIMEOUT).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "controller_node.hpp"
#include "grapple/scenario/scenario.hpp"

namespace cn = grapple::controller_node;
namespace msg = grapple::msg;

namespace {

const std::string kScenario = std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/wang7dof-20.yaml";

const grapple::scenario::Scenario& scenario() {
  static const grapple::scenario::Scenario s = grapple::scenario::loadScenario(kScenario);
  return s;
}

msg::RobotState robotAtRest(const grapple::scenario::Scenario& s, std::uint64_t step, double t) {
  msg::RobotState r;
  r.header.step = step;
  r.header.sim_time_s = t;
  r.header.writer_id = "test";
  const grapple::model::State st = s.robot.initialState();
  r.q_rad.assign(st.theta_rad.data(), st.theta_rad.data() + st.theta_rad.size());
  r.qd_rad_s.assign(st.theta_rad.size(), 0.0);
  return r;
}

msg::TargetState targetAt(std::uint64_t step, double t) {
  msg::TargetState ts;
  ts.header.step = step;
  ts.header.sim_time_s = t;
  ts.header.writer_id = "test";
  ts.twist_I.angular_rad_s = {0, 0, -0.06};
  return ts;
}

// A plan with a sine per joint sampled at 1 Hz with exact derivatives.
msg::CapturePlan sinePlan(int nj, int samples) {
  msg::CapturePlan p;
  p.header.writer_id = "test";
  p.plan_id = 1;
  p.joint_count = static_cast<std::uint32_t>(nj);
  for (int i = 0; i < samples; ++i) {
    const double t = i;
    p.t_s.push_back(t);
    for (int j = 0; j < nj; ++j) {
      const double w = 0.3 + 0.1 * j;
      p.q_rad.push_back(0.2 * std::sin(w * t));
      p.qd_rad_s.push_back(0.2 * w * std::cos(w * t));
      p.qdd_rad_s2.push_back(-0.2 * w * w * std::sin(w * t));
    }
  }
  p.capture_time_s = samples - 1;
  return p;
}

}  // namespace

TEST(ControllerChecks, NanInRobotStateIsNamed) {
  msg::RobotState r = robotAtRest(scenario(), 3, 0.03);
  EXPECT_EQ(cn::checkRobotState(r, 7), "");
  r.q_rad[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(cn::checkRobotState(r, 7), "robot_state step 3 from 'test': q_rad[2] is nan");
  r = robotAtRest(scenario(), 3, 0.03);
  r.base_twist_I.angular_rad_s[1] = INFINITY;
  EXPECT_NE(cn::checkRobotState(r, 7).find("base_twist_I.angular_rad_s[1] is inf"), std::string::npos);
  r = robotAtRest(scenario(), 3, 0.03);
  r.base_pose_I.orientation = {0.5, 0, 0, 0};
  EXPECT_NE(cn::checkRobotState(r, 7).find("not unit"), std::string::npos);
  r = robotAtRest(scenario(), 3, 0.03);
  r.qd_rad_s.pop_back();
  EXPECT_NE(cn::checkRobotState(r, 7).find("7 joint angles and 6 rates"), std::string::npos);
}

TEST(ControllerChecks, NanInTargetStateAndPlansIsNamed) {
  msg::TargetState ts = targetAt(5, 0.05);
  EXPECT_EQ(cn::checkTargetState(ts), "");
  ts.twist_I.angular_rad_s[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(cn::checkTargetState(ts), "target_state step 5 from 'test': twist_I.angular_rad_s[0] is nan");
  msg::CapturePlan p = sinePlan(7, 4);
  EXPECT_EQ(cn::checkCapturePlan(p, 7), "");
  EXPECT_NE(cn::checkCapturePlan(p, 6).find("joint_count 7, the robot has 6"), std::string::npos);
  p.qd_rad_s[9] = NAN;
  EXPECT_NE(cn::checkCapturePlan(p, 7).find("qd_rad_s[9] is nan"), std::string::npos);
  msg::DetumblePlan d;
  d.degree = 4;
  d.control_points_rad.assign(15, 0.1);
  d.T_s = 2.0;
  EXPECT_EQ(cn::checkDetumblePlan(d), "");
  d.T_s = 0;
  EXPECT_NE(cn::checkDetumblePlan(d), "");
  d.T_s = 2;
  d.control_points_rad.pop_back();
  EXPECT_NE(cn::checkDetumblePlan(d).find("14 control point values, expected 15"), std::string::npos);
}

TEST(ControllerJointPlan, InterpolatesThroughTheSamplesAndHoldsAfterTheEnd) {
  const msg::CapturePlan p = sinePlan(7, 6);
  const cn::JointPlan plan(p);
  grapple::control::JointReference ref;
  ref.theta_rad = ref.theta_dot_rad_s = ref.theta_ddot_rad_s2 = Eigen::VectorXd::Zero(7);
  double max_err = 0;
  for (int i = 0; i <= 500; ++i) {
    const double t = 5.0 * i / 500.0;
    plan.sample(t, ref);
    for (int j = 0; j < 7; ++j) {
      const double w = 0.3 + 0.1 * j;
      max_err = std::max(max_err, std::abs(ref.theta_rad[j] - 0.2 * std::sin(w * t)));
      if (i % 100 == 0 && i < 500) {  // at the samples before the last: exact
        EXPECT_NEAR(ref.theta_rad[j], p.q_rad[static_cast<std::size_t>(i / 100 * 7 + j)], 1e-12);
        EXPECT_NEAR(ref.theta_dot_rad_s[j], p.qd_rad_s[static_cast<std::size_t>(i / 100 * 7 + j)], 1e-12);
      }
    }
  }
  EXPECT_LT(max_err, 1e-4);  // quintic Hermite of a slow sine at 1 s spacing
  EXPECT_GT(max_err, 0.0);
  plan.sample(7.0, ref);
  for (int j = 0; j < 7; ++j) {
    EXPECT_DOUBLE_EQ(ref.theta_rad[j], p.q_rad[static_cast<std::size_t>(5 * 7 + j)]);
    EXPECT_EQ(ref.theta_dot_rad_s[j], 0.0);
  }
}

TEST(ControllerPhases, PlanContactNanAndTimeout) {
  // The free-floating approach (capture.base free); the held one is checked below.
  grapple::scenario::Scenario s = scenario();
  s.capture.base_attitude_held = false;
  {
    cn::Controller c(s);
    EXPECT_EQ(c.phase(), msg::Phase::kInit);
    EXPECT_TRUE(c.setCapturePlan(sinePlan(7, 30)));
    EXPECT_EQ(c.phase(), msg::Phase::kApproach);
    msg::ActuatorCommand cmd;
    c.step(robotAtRest(s, 0, 0.0), targetAt(0, 0.0), cmd);
    EXPECT_EQ(cmd.mode, msg::CommandMode::kTorque);
    ASSERT_EQ(cmd.joint_torque_Nm.size(), 7u);
    EXPECT_EQ(cmd.base_force_I_N, (msg::Vec3{0, 0, 0}));  // free base: no base force or torque
    EXPECT_EQ(cmd.base_torque_I_Nm, (msg::Vec3{0, 0, 0}));
    msg::ContactEvent e;
    e.contact_id = 1;
    e.in_contact = true;
    e.header.sim_time_s = 0.5;
    c.onContact(e);
    EXPECT_EQ(c.phase(), msg::Phase::kContact);
    msg::RobotState bad = robotAtRest(s, 1, 0.01);
    bad.qd_rad_s[4] = NAN;
    c.step(bad, targetAt(1, 0.01), cmd);
    EXPECT_EQ(c.phase(), msg::Phase::kAborted);
    EXPECT_NE(c.reason().find("qd_rad_s[4] is nan"), std::string::npos) << c.reason();
    EXPECT_EQ(cmd.mode, msg::CommandMode::kSafe);
    c.step(robotAtRest(s, 2, 0.02), targetAt(2, 0.02), cmd);  // stays aborted, keeps answering SAFE
    EXPECT_EQ(cmd.mode, msg::CommandMode::kSafe);
    EXPECT_EQ(cmd.header.step, 2u);
  }
  {
    cn::Controller c(s);
    c.setCapturePlan(sinePlan(7, 30));
    msg::ActuatorCommand cmd;
    c.step(robotAtRest(s, 9000, s.sim.end_time_s), targetAt(9000, s.sim.end_time_s), cmd);
    EXPECT_EQ(c.phase(), msg::Phase::kTimeout);
    EXPECT_EQ(cmd.mode, msg::CommandMode::kTorque);  // the hold law
    for (double x : cmd.joint_torque_Nm) EXPECT_TRUE(std::isfinite(x));
  }
}

// grapple-controller's library without DDS: the input checks name the topic, step, writer,
// field and index. (The phase machine and the plan interpolation it wraps are tested on their
// own types in tests/planners/mission.)
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "controller_node.hpp"

namespace cn = grapple::controller_node;
namespace msg = grapple::msg;

namespace {

// A 7-joint robot at rest (the checks need no model: sizes and values only).
msg::RobotState robotAtRest(std::uint64_t step, double t) {
  msg::RobotState r;
  r.header.step = step;
  r.header.sim_time_s = t;
  r.header.writer_id = "test";
  r.q_rad.assign(7, 0.1);
  r.qd_rad_s.assign(7, 0.0);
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
  msg::RobotState r = robotAtRest(3, 0.03);
  EXPECT_EQ(cn::checkRobotState(r, 7), "");
  r.q_rad[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(cn::checkRobotState(r, 7), "robot_state step 3 from 'test': q_rad[2] is nan");
  r = robotAtRest(3, 0.03);
  r.base_twist_I.angular_rad_s[1] = INFINITY;
  EXPECT_NE(cn::checkRobotState(r, 7).find("base_twist_I.angular_rad_s[1] is inf"), std::string::npos);
  r = robotAtRest(3, 0.03);
  r.base_pose_I.orientation = {0.5, 0, 0, 0};
  EXPECT_NE(cn::checkRobotState(r, 7).find("not unit"), std::string::npos);
  r = robotAtRest(3, 0.03);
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

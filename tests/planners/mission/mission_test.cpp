// The mission library on its own types: the capture plan's interpolation reproduces its samples
// and its checks name the field; the phase machine's transitions (plan -> APPROACH, contact ->
// CONTACT, a bad step -> ABORTED answering SAFE, end time -> TIMEOUT, END after the terminal
// phase); re-plans in lockstep and real time; the measures judge states against the capture.
#include <gtest/gtest.h>

#include <cmath>

#include "grapple/mission/controller.hpp"
#include "grapple/mission/joint_plan.hpp"
#include "grapple/mission/measures.hpp"
#include "grapple/detumble/workspace.hpp"
#include "grapple/scenario/scenario.hpp"

namespace mission = grapple::mission;
using mission::Phase;

namespace {

const std::string kScenario = std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/wang7dof-20.yaml";

const grapple::scenario::Scenario& scenario() {
  static const grapple::scenario::Scenario s = grapple::scenario::loadScenario(kScenario);
  return s;
}

mission::RobotSample robotAtRest(const grapple::scenario::Scenario& s, std::uint64_t step, double t) {
  mission::RobotSample r;
  r.step = step;
  r.t_s = t;
  r.state = s.robot.initialState();
  r.state.theta_dot_rad_s.setZero();
  r.state.v_B_I.setZero();
  r.state.w_B_I.setZero();
  r.tau_applied_Nm = Eigen::VectorXd::Zero(s.robot.model->nj());
  return r;
}

mission::TargetSample targetAt(std::uint64_t step, double t) {
  mission::TargetSample ts;
  ts.step = step;
  ts.t_s = t;
  ts.w_T_I_rad_s = {0, 0, -0.06};
  return ts;
}

// A plan with a sine per joint sampled at 1 Hz with exact derivatives.
mission::CapturePlan sinePlan(int nj, int samples, std::uint64_t id = 1) {
  mission::CapturePlan p;
  p.plan_id = id;
  p.joint_count = nj;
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
  p.predicted_fmax_n = 400.0 + static_cast<double>(id);
  return p;
}

}  // namespace

TEST(MissionJointPlan, InterpolatesThroughTheSamplesAndHoldsAfterTheEnd) {
  const mission::CapturePlan p = sinePlan(7, 6);
  const mission::JointPlan plan(p);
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

TEST(MissionJointPlan, ChecksNameTheField) {
  mission::CapturePlan p = sinePlan(7, 4);
  EXPECT_EQ(mission::checkCapturePlan(p, 7), "");
  EXPECT_EQ(mission::checkCapturePlan(p, 6), "joint_count 7, the robot has 6 joints");
  p.qd_rad_s[9] = NAN;
  EXPECT_EQ(mission::checkCapturePlan(p, 7), "qd_rad_s[9] is nan");
  p = sinePlan(7, 4);
  p.t_s[2] = p.t_s[1];
  EXPECT_EQ(mission::checkCapturePlan(p, 7), "t_s not increasing at sample 2");
  p = sinePlan(7, 1);
  EXPECT_EQ(mission::checkCapturePlan(p, 7), "1 samples (need at least 2)");
  EXPECT_THROW(mission::JointPlan{p}, std::invalid_argument);
}

TEST(MissionController, PlanContactBadStepAndTimeout) {
  // The free-floating approach (capture.base free).
  grapple::scenario::Scenario s = scenario();
  s.capture.base_attitude_held = false;
  {
    mission::Controller c(s);
    EXPECT_EQ(c.phase(), Phase::kInit);
    EXPECT_EQ(c.offerCapturePlan(sinePlan(7, 30)), mission::Controller::Offer::kFlown);
    EXPECT_EQ(c.phase(), Phase::kApproach);
    const mission::Command& cmd = c.step(robotAtRest(s, 0, 0.0), targetAt(0, 0.0));
    EXPECT_EQ(cmd.mode, mission::CommandMode::kTorque);
    ASSERT_EQ(cmd.u.size(), 13);
    EXPECT_EQ(cmd.u.head<6>().norm(), 0.0);  // free base: no base force or torque
    EXPECT_GT(cmd.u.tail<7>().norm(), 0.0);
    EXPECT_EQ(cmd.capture_plan_id, 1u);
    c.onContact({.contact_id = 1, .in_contact = true, .t_s = 0.5, .onset_velocity_m_s = 0.05, .peak_force_n = 0, .duration_s = 0});
    EXPECT_EQ(c.phase(), Phase::kContact);
    c.stepUnusable(1, 0.01, "robot_state step 1: qd_rad_s[4] is nan");
    EXPECT_EQ(c.phase(), Phase::kAborted);
    EXPECT_EQ(c.reason(), "robot_state step 1: qd_rad_s[4] is nan");
    EXPECT_EQ(c.step(robotAtRest(s, 2, 0.02), targetAt(2, 0.02)).mode, mission::CommandMode::kSafe);  // stays SAFE
    EXPECT_EQ(c.step(robotAtRest(s, 3, 0.03), targetAt(3, 0.03)).step, 3u);
    // A robot and a target of different steps cannot be used together.
    mission::Controller d(s);
    d.offerCapturePlan(sinePlan(7, 30));
    EXPECT_EQ(d.step(robotAtRest(s, 4, 0.04), targetAt(5, 0.05)).mode, mission::CommandMode::kSafe);
    EXPECT_NE(d.reason().find("robot_state step 4 paired with target_state step 5"), std::string::npos) << d.reason();
  }
  {
    mission::Controller c(s);
    c.offerCapturePlan(sinePlan(7, 30));
    const mission::Command& cmd = c.step(robotAtRest(s, 9000, s.sim.end_time_s), targetAt(9000, s.sim.end_time_s));
    EXPECT_EQ(c.phase(), Phase::kTimeout);
    EXPECT_EQ(cmd.mode, mission::CommandMode::kEnd);  // the hold law's command, the last one (end_after 0)
    for (Eigen::Index i = 0; i < cmd.u.size(); ++i) EXPECT_TRUE(std::isfinite(cmd.u[i]));
    EXPECT_TRUE(c.ended());
  }
  {  // END only after end_after_terminal_s; negative: never.
    mission::Controller c(s, {.realtime = false, .end_after_terminal_s = 0.5});
    c.offerCapturePlan(sinePlan(7, 30));
    const double t0 = s.sim.end_time_s;
    EXPECT_EQ(c.step(robotAtRest(s, 100, t0), targetAt(100, t0)).mode, mission::CommandMode::kTorque);
    EXPECT_EQ(c.step(robotAtRest(s, 101, t0 + 0.3), targetAt(101, t0 + 0.3)).mode, mission::CommandMode::kTorque);
    EXPECT_EQ(c.step(robotAtRest(s, 102, t0 + 0.5), targetAt(102, t0 + 0.5)).mode, mission::CommandMode::kEnd);
    mission::Controller never(s, {.realtime = false, .end_after_terminal_s = -1});
    never.offerCapturePlan(sinePlan(7, 30));
    EXPECT_EQ(never.step(robotAtRest(s, 100, t0 + 9), targetAt(100, t0 + 9)).mode, mission::CommandMode::kTorque);
  }
}

TEST(MissionController, LockstepFliesTheFirstPlanRealTimeTheNewest) {
  const grapple::scenario::Scenario& s = scenario();
  mission::Controller lock(s);
  EXPECT_EQ(lock.offerCapturePlan(sinePlan(7, 30, 1)), mission::Controller::Offer::kFlown);
  EXPECT_EQ(lock.offerCapturePlan(sinePlan(7, 30, 2)), mission::Controller::Offer::kIgnored);
  EXPECT_EQ(lock.lawMetrics().ignored_replans, 1u);
  EXPECT_EQ(lock.step(robotAtRest(s, 0, 0.0), targetAt(0, 0.0)).capture_plan_id, 1u);
  mission::Controller rt(s, {.realtime = true, .end_after_terminal_s = 0});
  rt.offerCapturePlan(sinePlan(7, 30, 1));
  EXPECT_EQ(rt.offerCapturePlan(sinePlan(7, 30, 2)), mission::Controller::Offer::kFlown);
  EXPECT_EQ(rt.step(robotAtRest(s, 0, 0.0), targetAt(0, 0.0)).capture_plan_id, 2u);
  // A malformed plan aborts, naming it.
  mission::Controller bad(s);
  mission::CapturePlan p = sinePlan(7, 30, 7);
  p.q_rad[3] = NAN;
  EXPECT_EQ(bad.offerCapturePlan(p), mission::Controller::Offer::kRefused);
  EXPECT_EQ(bad.phase(), Phase::kAborted);
  EXPECT_NE(bad.reason().find("capture plan 7 (planned at step 0): q_rad[3] is nan"), std::string::npos) << bad.reason();
}

TEST(MissionMeasures, StatesCountAfterTheLatchAndTheSummaryHasTheMissionsKeys) {
  const grapple::scenario::Scenario& s = scenario();
  mission::Measures m(s);
  mission::RobotSample r = robotAtRest(s, 0, 1.0);
  r.tau_applied_Nm[2] = -3.5;
  r.state.w_B_I = {0, 0.2, 0};  // before the latch: not a base-rate figure
  m.apply(r);
  mission::TargetSample t = targetAt(0, 1.0);
  t.euler_torque_T_Nm = {9, 9, 9};  // before the latch: not counted
  m.apply(t);
  mission::CaptureEvent cap;
  cap.capture_id = 1;
  cap.capture_time_s = 2.0;
  m.apply(cap);
  r = robotAtRest(s, 1, 2.0);
  r.state.w_B_I = {0.003, 0, 0.004};  // the latch transient
  m.apply(r);
  t = targetAt(1, 2.0);
  t.euler_torque_T_Nm = {-5, 0, 0};  // within one period of the latch: the latch peak
  m.apply(t);
  r = robotAtRest(s, 2, 2.0 + mission::kSettleAfterLatchS);
  r.state.w_B_I = {0, 1e-4, 0};
  m.apply(r);
  t = targetAt(2, 2.6);
  t.euler_torque_T_Nm = {0.1, -0.2, 0.3};
  m.apply(t);
  const mission::Observations& ob = m.observations();
  EXPECT_EQ(ob.max_approach_joint_torque_nm, 3.5);
  EXPECT_DOUBLE_EQ(ob.max_base_rate_rad_s, 0.005);
  EXPECT_DOUBLE_EQ(ob.max_base_rate_settled_rad_s, 1e-4);
  EXPECT_EQ(ob.latch_peak_ee_torque_nm, (std::array<double, 3>{5, 0, 0}));
  EXPECT_EQ(ob.max_abs_ee_torque_nm, (std::array<double, 3>{0.1, 0.2, 0.3}));
  EXPECT_DOUBLE_EQ(ob.final_target_rate_rad_s, 0.06);
  EXPECT_EQ(ob.robot_states, 3u);
  // The controller's summary carries mission.md's keys, measured from what it stepped on.
  mission::Controller c(s);
  c.offerCapturePlan(sinePlan(7, 30));
  c.step(robotAtRest(s, 0, 0.0), targetAt(0, 0.0));
  const nlohmann::ordered_json j = c.summary();
  for (const char* key : {"phase", "reason", "steps", "capture_time_s", "predicted_fmax_n", "measured_fmax_n",
                          "max_abs_ee_torque_nm", "max_base_rate_settled_rad_s", "max_ee_pos_err_m", "states_measured",
                          "law"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["phase"], "APPROACH");
  EXPECT_EQ(j["predicted_fmax_n"], 401.0);
  EXPECT_EQ(j["states_measured"], 2);
  EXPECT_TRUE(j["capture_time_s"].is_null());
}

// A plan the robot cannot fly is refused with the bound it breaks (issue 14, bad input from
// peers): a capture plan outside a joint limit, a detumble path whose torque on the estimated
// target exceeds the scenario's limit (certified again here as the detumbler certifies it).
TEST(MissionController, PlansOutsideTheRobotsLimitsAreRefusedNamingTheBound) {
  const grapple::scenario::Scenario& s = scenario();
  {
    mission::Controller c(s);
    mission::CapturePlan p = sinePlan(7, 30, 4);
    const double upper = s.robot.model->jointUpperLimits_rad()[2];
    ASSERT_TRUE(std::isfinite(upper)) << "wang7dof-20's joint 3 has limits";
    p.q_rad[5 * 7 + 2] = upper + 0.01;
    EXPECT_EQ(c.offerCapturePlan(p), mission::Controller::Offer::kRefused);
    EXPECT_EQ(c.phase(), Phase::kAborted);
    const std::string joint = s.robot.model->jointNames()[2];
    EXPECT_NE(c.reason().find("capture plan 4 (planned at step 0): sample 5 (t = 5.000 s): joint '" + joint + "'"),
              std::string::npos)
        << c.reason();
    EXPECT_NE(c.reason().find("outside its limits"), std::string::npos) << c.reason();
  }
  // Captured: the robot at its initial configuration holding the target where it is.
  const auto captured = [&](mission::Controller& c) {
    c.offerCapturePlan(sinePlan(7, 30));
    mission::CaptureEvent e;
    e.capture_id = 1;
    e.capture_time_s = 1.0;
    e.robot = s.robot.initialState();
    e.target.p_T_I_m = s.target.p_T_I_m;
    e.grasp = grapple::detumble::graspFromRobot(*s.robot.model, s.robot.endEffector(), e.robot, s.target.p_T_I_m,
                                                Eigen::Vector3d::Zero());
    ASSERT_TRUE(c.onCapture(e));
    ASSERT_EQ(c.phase(), Phase::kCaptured) << c.reason();
  };
  mission::DetumblePlan d;
  d.plan_id = 9;
  d.capture_id = 1;
  d.start_time_s = 1.0;
  d.path.degree = 4;
  d.path.control_points = Eigen::MatrixXd::Zero(3, 5);
  {  // at rest all along: no torque, flown
    mission::Controller c(s);
    captured(c);
    d.T_s = d.path.duration_s = 2.0;
    EXPECT_TRUE(c.setDetumblePlan(d)) << c.reason();
    EXPECT_EQ(c.phase(), Phase::kDetumbling);
  }
  {  // a turn of 1 rad about z in 0.2 s: far above 0.6 N m on the estimate
    mission::Controller c(s);
    captured(c);
    d.T_s = d.path.duration_s = 0.2;
    d.path.control_points(0, 4) = 1.0;
    EXPECT_FALSE(c.setDetumblePlan(d));
    EXPECT_EQ(c.phase(), Phase::kAborted);
    EXPECT_NE(c.reason().find("detumble plan 9 for capture 1: the estimated target's torque is not within the limits"),
              std::string::npos)
        << c.reason();
    EXPECT_NE(c.reason().find("limit (0.6, 0.6, 0.6) N m"), std::string::npos) << c.reason();
  }
}

// Pre-capture joint-space tracking and the hold law on the free-floating 7-DOF robot (capture.md
// §1): the computed-torque identity on the true dynamics, closed-loop tracking of a smooth joint
// trajectory (RK4 at 1 kHz, zero-order hold at 100 Hz) with the momentum conserved (no base force
// or torque), the base-attitude-hold option, the hold law and the error paths.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "capture_case.hpp"
#include "grapple/control/joint_tracking.hpp"

namespace gc = grapple::control;
namespace gm = grapple::model;
namespace gs = grapple::scenario;
namespace gt = grapple::control::testing;

namespace {

const gs::Scenario& scenario20() {
  static const gs::Scenario s = gs::loadScenario(GRAPPLE_SOURCE_DIR "/scenarios/wang7dof-20.yaml");
  return s;
}

// theta_d(t) = theta0 + a_i sin(w_i t + p_i) - a_i sin(p_i): smooth, starts at theta0.
struct Sine {
  Eigen::VectorXd theta0, a, w, p;
  void fill(double t, gc::JointReference& r) const {
    for (int i = 0; i < theta0.size(); ++i) {
      r.theta_rad[i] = theta0[i] + a[i] * (std::sin(w[i] * t + p[i]) - std::sin(p[i]));
      r.theta_dot_rad_s[i] = a[i] * w[i] * std::cos(w[i] * t + p[i]);
      r.theta_ddot_rad_s2[i] = -a[i] * w[i] * w[i] * std::sin(w[i] * t + p[i]);
    }
  }
};

Sine sine(const Eigen::VectorXd& theta0) {
  const int n = static_cast<int>(theta0.size());
  Sine s{theta0, Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (int i = 0; i < n; ++i) {
    s.a[i] = 0.15 + 0.02 * i;
    s.w[i] = 0.8 + 0.15 * i;
    s.p[i] = 0.3 * i;
  }
  return s;
}

gc::JointReference sized(int nj) {
  gc::JointReference r;
  r.theta_rad = r.theta_dot_rad_s = r.theta_ddot_rad_s2 = Eigen::VectorXd::Zero(nj);
  return r;
}

// A moving state: joints off the reference, the base velocities those of zero momentum.
gm::State movingState(const gm::Model& m, const gm::State& s0) {
  gm::State s = s0;
  gm::Data d(m);
  for (int i = 0; i < m.nj(); ++i) {
    s.theta_rad[i] += 0.02 * std::cos(1.0 + i);
    s.theta_dot_rad_s[i] = 0.1 * std::sin(2.0 + i);
  }
  const gm::Vector6d tw = gm::baseTwistFromMomentum(m, d, s, {});
  s.v_B_I = tw.head<3>();
  s.w_B_I = tw.tail<3>();
  return s;
}

}  // namespace

TEST(JointTracking, ComputedTorqueGivesTheCommandedJointAccelerations) {
  const gs::Scenario& sc = scenario20();
  const gm::Model& m = *sc.robot.model;
  const gm::State s = movingState(m, sc.robot.initialState());
  gc::JointReference r = sized(m.nj());
  sine(sc.robot.theta0_rad).fill(0.7, r);
  r.q_IB_d = Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY()));
  gm::Data d(m);
  for (const gc::BaseMode mode : {gc::BaseMode::kFree, gc::BaseMode::kHoldAttitude}) {
    gc::JointTrackingSettings set;
    set.base = mode;
    gc::JointTrackingData data(m);
    const gc::JointTrackingResult res = gc::jointTrackingControl(m, set, data, s, r);
    ASSERT_EQ(res.status, gc::ControlStatus::kOk);
    ASSERT_TRUE(gm::forwardDynamics(m, d, s, data.u));
    const Eigen::VectorXd expected = r.theta_ddot_rad_s2 + 4.0 * (r.theta_dot_rad_s - s.theta_dot_rad_s) +
                                     5.0 * (r.theta_rad - s.theta_rad);
    EXPECT_LT((d.phi_ddot.tail(m.nj()) - expected).norm(), 1e-9 * (1.0 + expected.norm()));
    EXPECT_EQ(data.u.head<3>(), Eigen::Vector3d::Zero());
    if (mode == gc::BaseMode::kFree) {
      EXPECT_EQ(data.u.segment<3>(3), Eigen::Vector3d::Zero());
    } else {
      const Eigen::Vector3d w_dot = -4.0 * s.w_B_I + 5.0 * gc::quaternionErrorVector(r.q_IB_d, s.q_IB);
      EXPECT_LT((d.phi_ddot.segment<3>(3) - w_dot).norm(), 1e-9 * (1.0 + w_dot.norm()));
      EXPECT_GT(data.u.segment<3>(3).norm(), 1e-3);  // a base torque is needed for it
    }
  }
}

namespace {

struct TrackRun {
  double max_err_rad = 0.0, max_rate_rad_s = 0.0, dP = 0.0, dL = 0.0, P0 = 0.0, L0 = 0.0;
};

// 5 s of the sine reference, control every per_control sim steps of 1 ms (zero-order hold).
TrackRun trackSine(int per_control) {
  const gs::Scenario& sc = scenario20();
  const gm::Model& m = *sc.robot.model;
  const Sine ref = sine(sc.robot.theta0_rad);
  gc::JointReference r = sized(m.nj());
  ref.fill(0.0, r);
  gm::State s = sc.robot.initialState();
  s.theta_rad = r.theta_rad;
  s.theta_dot_rad_s = r.theta_dot_rad_s;
  gm::Data d(m);
  const gm::Vector6d tw = gm::baseTwistFromMomentum(m, d, s, {});  // zero momentum
  s.v_B_I = tw.head<3>();
  s.w_B_I = tw.tail<3>();
  // A small non-zero momentum too: the law must not depend on it being zero.
  s.v_B_I += Eigen::Vector3d(1e-3, -2e-3, 0.5e-3);
  s.w_B_I += Eigen::Vector3d(-1e-3, 0.5e-3, 1e-3);
  const gm::Momentum h0 = gm::momentum(m, d, s);

  gc::JointTrackingSettings set = gc::jointTrackingSettingsFromScenario(sc);
  set.base = gc::BaseMode::kFree;  // the free-floating law: no base force or torque, momentum kept
  gc::JointTrackingData data(m);
  gt::Rk4 rk4(m);
  TrackRun out;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nv());
  for (int k = 0; k < 5000; ++k) {
    ref.fill(k * 1e-3, r);
    out.max_err_rad = std::max(out.max_err_rad, (r.theta_rad - s.theta_rad).cwiseAbs().maxCoeff());
    out.max_rate_rad_s = std::max(out.max_rate_rad_s, s.theta_dot_rad_s.cwiseAbs().maxCoeff());
    if (k % per_control == 0) {
      EXPECT_EQ(gc::jointTrackingControl(m, set, data, s, r).status, gc::ControlStatus::kOk);
      u = data.u;
    }
    EXPECT_TRUE(rk4.step(s, u, 1e-3));
  }
  const gm::Momentum h1 = gm::momentum(m, d, s);
  out.dP = (h1.P_I - h0.P_I).norm();
  out.dL = (h1.L_I - h0.L_I).norm();
  out.P0 = h0.P_I.norm();
  out.L0 = h0.L_I.norm();
  std::printf("[joint tracking, control every %d ms] 5 s, max |theta error| %.3g rad (max joint "
              "rate %.3g rad/s), momentum change |dP| %.3g (|P| %.3g), |dL| %.3g (|L| %.3g)\n",
              per_control, out.max_err_rad, out.max_rate_rad_s, out.dP, out.P0, out.dL, out.L0);
  return out;
}

}  // namespace

// The tracking error is that of the zero-order hold (computed torque is exact, the test above):
// at 100 Hz it is ~1e-3 rad for this reference (feed-forward late by half a period on average),
// and it falls with the hold period. Momentum: u has no base force or torque, so P and L only
// change by the integrator's error (RK4 at 1 ms).
TEST(JointTracking, FollowsASmoothTrajectoryAndConservesMomentum) {
  const TrackRun at100 = trackSine(10);  // scenario control.rate_hz
  const TrackRun at1000 = trackSine(1);
  EXPECT_GT(at100.max_rate_rad_s, 0.3);  // the arm really moved
  EXPECT_LT(at100.max_err_rad, 2e-3);
  EXPECT_LT(at1000.max_err_rad, 0.2 * at100.max_err_rad);
  for (const TrackRun& r : {at100, at1000}) {
    EXPECT_LT(r.dP, 1e-7);
    EXPECT_LT(r.dL, 1e-7);
  }
}

TEST(JointTracking, HoldAttitudeModeStopsTheBaseRotation) {
  const gs::Scenario& sc = scenario20();
  const gm::Model& m = *sc.robot.model;
  const Sine ref = sine(sc.robot.theta0_rad);
  gc::JointReference r = sized(m.nj());
  ref.fill(0.0, r);
  gm::State s = sc.robot.initialState();
  s.theta_rad = r.theta_rad;
  s.theta_dot_rad_s = r.theta_dot_rad_s;
  s.w_B_I = Eigen::Vector3d(5e-3, -3e-3, 4e-3);
  r.q_IB_d = s.q_IB;
  gm::Data d(m);
  const gm::Momentum h0 = gm::momentum(m, d, s);
  gc::JointTrackingSettings set;
  set.base = gc::BaseMode::kHoldAttitude;
  gc::JointTrackingData data(m);
  gt::Rk4 rk4(m);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nv());
  double max_err = 0.0;
  for (int k = 0; k < 6000; ++k) {
    ref.fill(k * 1e-3, r);
    max_err = std::max(max_err, (r.theta_rad - s.theta_rad).cwiseAbs().maxCoeff());
    if (k % 10 == 0) {
      gc::jointTrackingControl(m, set, data, s, r);
      u = data.u;
    }
    ASSERT_TRUE(rk4.step(s, u, 1e-3));
  }
  const double angle = 2.0 * gc::quaternionErrorVector(r.q_IB_d, s.q_IB).norm();
  std::printf("[joint tracking, base held] after 6 s |w_B| %.3g rad/s, base angle %.3g rad, "
              "max |theta error| %.3g rad\n", s.w_B_I.norm(), angle, max_err);
  EXPECT_LT(s.w_B_I.norm(), 1e-4);
  EXPECT_LT(angle, 1e-4);
  EXPECT_LT(max_err, 2e-3);  // zero-order hold, as above
  // No base force: the linear momentum is kept (the base torque changes L).
  EXPECT_LT((gm::momentum(m, d, s).P_I - h0.P_I).norm(), 1e-9);
}

TEST(HoldControl, BringsTheJointsToRest) {
  const gs::Scenario& sc = scenario20();
  const gm::Model& m = *sc.robot.model;
  for (const double kp : {0.0, 5.0}) {
    gm::State s = movingState(m, sc.robot.initialState());
    const Eigen::VectorXd hold = sc.robot.theta0_rad;
    gc::JointTrackingSettings set;
    set.joints = {4.0, kp};
    gc::JointTrackingData data(m);
    gt::Rk4 rk4(m);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nv());
    for (int k = 0; k < 5000; ++k) {
      if (k % 10 == 0) {
        ASSERT_EQ(gc::holdControl(m, set, data, s, hold).status, gc::ControlStatus::kOk);
        u = data.u;
      }
      ASSERT_TRUE(rk4.step(s, u, 1e-3));
    }
    EXPECT_LT(s.theta_dot_rad_s.cwiseAbs().maxCoeff(), 1e-3) << kp;
    if (kp > 0.0) {
      EXPECT_LT((s.theta_rad - hold).cwiseAbs().maxCoeff(), 1e-3);
    }
  }
}

TEST(JointTrackingErrors, BadInputsThrowControlError) {
  const gs::Scenario& sc = scenario20();
  const gm::Model& m = *sc.robot.model;
  gc::JointTrackingData data(m);
  const gc::JointTrackingSettings set;
  gc::JointReference r = sized(m.nj());
  const gm::State s = sc.robot.initialState();
  EXPECT_EQ(gc::jointTrackingControl(m, set, data, s, r).status, gc::ControlStatus::kOk);
  gc::JointReference bad = r;
  bad.theta_dot_rad_s.resize(6);
  EXPECT_THROW(gc::jointTrackingControl(m, set, data, s, bad), gc::ControlError);
  bad = r;
  bad.theta_ddot_rad_s2[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(gc::jointTrackingControl(m, set, data, s, bad), gc::ControlError);
  gm::State sn = s;
  sn.v_B_I.y() = std::numeric_limits<double>::quiet_NaN();
  try {
    gc::jointTrackingControl(m, set, data, sn, r);
    ADD_FAILURE() << "no throw";
  } catch (const gc::ControlError& e) {
    EXPECT_NE(std::string(e.what()).find("v_B_I"), std::string::npos) << e.what();
  }
  EXPECT_THROW(gc::holdControl(m, set, data, s, Eigen::VectorXd::Zero(3)), gc::ControlError);
  gc::JointTrackingSettings neg;
  neg.joints.kd_per_s = -1.0;
  EXPECT_THROW(gc::jointTrackingControl(m, neg, data, s, r), gc::ControlError);
  // Data of another model.
  const gs::Scenario z = gs::loadScenario(GRAPPLE_SOURCE_DIR "/scenarios/zhang3dof.yaml");
  gc::JointTrackingData other(*z.robot.model);
  EXPECT_THROW(gc::jointTrackingControl(m, set, other, s, r), gc::ControlError);
}

// Closed loop after capture (detumble.md §4-5): the controller with the ESTIMATED target (scenario
// estimate offset) drives the TRUE combined system (robot + true target merged rigidly, RK4 of
// model::forwardDynamics at sim.dt_s = 1 kHz) with a zero-order hold at control.rate_hz
// (100 Hz), along the detumbling path that grapple_detumble plans for the capture instant (with
// the IK workspace hook). Checked against the paper's reported performance (detumble.md §5):
// base rate, end-effector tracking, target brought to rest. Numbers are printed for
// docs/control.md. The paper's "base rate below 1e-3 rad/s throughout" cannot hold from the
// latch: its own capture-instant base rate is 7.4e-3 rad/s (detumble.md §5); we check that the
// rate is below 1e-3 from 0.5 s on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "capture_case.hpp"
#include "grapple/control/coordination.hpp"
#include "grapple/detumble/detumble.hpp"

namespace gc = grapple::control;
namespace gd = grapple::detumble;
namespace gm = grapple::model;
namespace gt = grapple::control::testing;

namespace {

struct Metrics {
  double T_s = 0.0;
  double base_rate_at_capture = 0.0;
  double max_base_rate = 0.0;            // over the whole run
  double max_base_rate_after_1s = 0.0;   // after the capture transient
  double t_base_rate_settled_s = 0.0;    // last time |w_B| >= 1e-3
  double max_base_angle_rad = 0.0;       // 2 |d_eps_b|
  double max_ee_pos_err_m = 0.0, t_max_ee_pos_err_s = 0.0;
  double max_ee_eps_err = 0.0, t_max_ee_eps_err_s = 0.0;
  double target_rate_at_T_plus_2 = 0.0;
  double max_abs_tau_b = 0.0, max_abs_tau_m = 0.0;
  double max_target_com_drift_m = 0.0;   // |p_T - r_t^s| of the true target
  double momentum_P = 0.0;               // |P| at the end (no base force: stays 0)
  double final_joint_rate = 0.0;         // max |theta_dot| at the end
  Eigen::Vector3d max_abs_target_torque_T = Eigen::Vector3d::Zero();  // true I w_dot + w x I w, T axes
  Eigen::Vector3d max_abs_path_torque_true_T = Eigen::Vector3d::Zero();  // the path's, true inertia
};

Metrics run(const std::string& file, bool truth_estimate = false, bool paper_base_attitude = true,
            double after_T_s = 2.0, double nullspace_damping_per_s = 0.0) {
  const gt::CaptureCase c = gt::makeCaptureCase(file, paper_base_attitude);
  EXPECT_LT(c.ik_error, 1e-9);
  gd::DetumbleProblem p = gd::problemFromScenario(c.sc, c.phi_s_rad, c.phi_dot_s_rad_s);
  p.workspace_ok = gd::makeWorkspaceCheck(c.robot, c.ee, c.state, c.grasp);
  const gd::DetumbleResult plan = gd::solveDetumble(p, gd::optionsFromScenario(c.sc));
  EXPECT_EQ(plan.status, gd::DetumbleStatus::kSolved) << gd::toString(plan.status);

  const gc::TargetMassProperties truth = gc::targetTruth(c.sc);
  const gc::CoordinationModel cm(*c.robot, c.ee, truth_estimate ? truth : gc::targetEstimate(c.sc),
                                 c.grasp);
  const gm::Model plant = gc::combinedModel(*c.robot, c.ee, truth, c.grasp);
  gc::CoordinationData data(cm);
  gc::CoordinationSettings settings = gc::coordinationSettingsFromScenario(c.sc);
  settings.nullspace_damping_per_s = nullspace_damping_per_s;
  gc::CoordinationReference ref;
  ref.path = plan.path;
  ref.q_IB_d = c.state.q_IB;

  Metrics out;
  out.T_s = plan.path.duration_s;
  out.base_rate_at_capture = c.state.w_B_I.norm();
  for (int k = 0; k <= 20000; ++k)
    out.max_abs_path_torque_true_T = out.max_abs_path_torque_true_T.cwiseMax(
        plan.path.torqueB(out.T_s * k / 20000.0, truth.I_T_kgm2).cwiseAbs());
  const double dt = c.sc.sim.dt_s;
  const int per_control = static_cast<int>(std::lround(1.0 / (c.sc.control.rate_hz * dt)));
  const int steps = static_cast<int>(std::lround((out.T_s + after_T_s) / dt));
  gt::Rk4 rk4(plant);
  gm::Data dp(plant), da(plant);
  Eigen::MatrixXd J_p(6, plant.nv());
  const Eigen::Isometry3d X_BT = gc::targetPoseInBody(c.ee, c.grasp);
  const gm::PointRef target_com{c.ee.body, X_BT.translation(), X_BT.linear()};
  gm::State s = c.state;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(plant.nv());
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    // Errors of the true system against the reference, every sim step.
    gm::forwardKinematics(plant, dp, s);
    const gc::EndEffectorReference r = gc::endEffectorReference(plan.path, c.grasp, t);
    const Eigen::Isometry3d X = gm::pointPose(plant, dp, c.ee);
    const double e_p = (r.p_E_I_m - X.translation()).norm();
    const double e_eps = gc::quaternionErrorVector(r.q_IE, Eigen::Quaterniond(X.linear())).norm();
    if (e_p > out.max_ee_pos_err_m) {
      out.max_ee_pos_err_m = e_p;
      out.t_max_ee_pos_err_s = t;
    }
    if (e_eps > out.max_ee_eps_err) {
      out.max_ee_eps_err = e_eps;
      out.t_max_ee_eps_err_s = t;
    }
    out.max_base_rate = std::max(out.max_base_rate, s.w_B_I.norm());
    if (s.w_B_I.norm() >= 1e-3) out.t_base_rate_settled_s = t;
    if (t >= 1.0) out.max_base_rate_after_1s = std::max(out.max_base_rate_after_1s, s.w_B_I.norm());
    out.max_base_angle_rad =
        std::max(out.max_base_angle_rad, 2.0 * gc::quaternionErrorVector(ref.q_IB_d, s.q_IB).norm());
    out.max_target_com_drift_m = std::max(
        out.max_target_com_drift_m, (gm::pointPose(plant, dp, target_com).translation() - c.grasp.p_T_I_m).norm());
    if (k == steps) {
      out.target_rate_at_T_plus_2 = gm::pointVelocity(plant, dp, c.ee).tail<3>().norm();
      out.momentum_P = gm::momentum(plant, dp, s).P_I.norm();
      out.final_joint_rate = s.theta_dot_rad_s.cwiseAbs().maxCoeff();
      break;
    }
    if (k % per_control == 0) {
      const gc::CoordinationResult res = gc::coordinationControl(cm, settings, ref, data, s, t);
      EXPECT_EQ(res.status, gc::ControlStatus::kOk) << t;
      u = data.u;
      out.max_abs_tau_b = std::max(out.max_abs_tau_b, u.segment<3>(3).cwiseAbs().maxCoeff());
      out.max_abs_tau_m = std::max(out.max_abs_tau_m, u.tail(plant.nj()).cwiseAbs().maxCoeff());
    }
    // The torque the true target feels (mission summary's max_abs_ee_torque_nm): its Euler
    // torque from the true accelerations under u, in target axes.
    if (gm::forwardDynamics(plant, da, s, u)) {
      gm::pointJacobian(plant, dp, c.ee, J_p);
      const Eigen::Vector3d w_dot_I =
          (J_p * da.phi_ddot).tail<3>() + gm::pointJacobianDotTimesV(plant, da, s, c.ee).tail<3>();
      const Eigen::Matrix3d R_IT = X.linear() * c.grasp.R_TE.transpose();
      const Eigen::Vector3d w_T = R_IT.transpose() * gm::pointVelocity(plant, dp, c.ee).tail<3>();
      const Eigen::Vector3d tau_T = truth.I_T_kgm2 * (R_IT.transpose() * w_dot_I) + w_T.cross(truth.I_T_kgm2 * w_T);
      out.max_abs_target_torque_T = out.max_abs_target_torque_T.cwiseMax(tau_T.cwiseAbs());
    }
    if (!rk4.step(s, u, dt)) {
      ADD_FAILURE() << "forward dynamics failed at t = " << t;
      break;
    }
  }
  std::printf(
      "[closed loop %s%s] T %.3f s | base rate: at capture %.3g, max %.3g, max after 1 s %.3g rad/s,"
      " below 1e-3 from %.2f s,"
      " max base angle %.3g rad | ee: max |dr| %.3g m (at %.2f s), max |d eps| %.3g (at %.2f s) |"
      " target rate at T+2 %.3g"
      " rad/s (max joint rate %.3g rad/s) | target CoM drift %.3g m | max |tau_b| %.3g, |tau_m| %.3g N m | |P| %.2g |"
      " true target torque max |tau_T| (%.3g, %.3g, %.3g) N m (limit %.2g; the path's with the true"
      " inertia (%.3g, %.3g, %.3g))\n",
      file.c_str(), truth_estimate ? " (estimate = truth)" : "", out.T_s, out.base_rate_at_capture,
      out.max_base_rate, out.max_base_rate_after_1s, out.t_base_rate_settled_s, out.max_base_angle_rad, out.max_ee_pos_err_m,
      out.t_max_ee_pos_err_s, out.max_ee_eps_err, out.t_max_ee_eps_err_s, out.target_rate_at_T_plus_2, out.final_joint_rate, out.max_target_com_drift_m, out.max_abs_tau_b,
      out.max_abs_tau_m, out.momentum_P, out.max_abs_target_torque_T.x(), out.max_abs_target_torque_T.y(),
      out.max_abs_target_torque_T.z(), c.sc.detumble.torque_limit_nm.maxCoeff(),
      out.max_abs_path_torque_true_T.x(), out.max_abs_path_torque_true_T.y(),
      out.max_abs_path_torque_true_T.z());
  return out;
}

}  // namespace

TEST(ClosedLoop, PaperCase20PercentOffset) {
  const Metrics m = run("wang7dof-20.yaml");
  EXPECT_LT(m.t_base_rate_settled_s, 0.5);  // from 7.4e-3 (5.6e-3 heavy) rad/s at the latch
  EXPECT_LT(m.max_base_rate_after_1s, 1e-3);
  EXPECT_LT(m.max_ee_pos_err_m, 2e-3);
  EXPECT_LT(m.max_ee_eps_err, 1e-3);
  EXPECT_LT(m.target_rate_at_T_plus_2, 1e-3);
}

TEST(ClosedLoop, PaperCase50PercentOffset) {
  const Metrics m = run("wang7dof-50.yaml");
  EXPECT_LT(m.t_base_rate_settled_s, 0.5);  // from 7.4e-3 (5.6e-3 heavy) rad/s at the latch
  EXPECT_LT(m.max_base_rate_after_1s, 1e-3);
  EXPECT_LT(m.max_ee_pos_err_m, 2e-3);
  EXPECT_LT(m.max_ee_eps_err, 1e-3);
  EXPECT_LT(m.target_rate_at_T_plus_2, 1e-3);
}

// The base at the scenario's initial attitude, not the paper's (capture_case.hpp says why).
TEST(ClosedLoop, LowerMassRatioCase) {
  const Metrics m = run("wang7dof-heavy.yaml", false, false);
  EXPECT_LT(m.t_base_rate_settled_s, 0.5);  // from 7.4e-3 (5.6e-3 heavy) rad/s at the latch
  EXPECT_LT(m.max_base_rate_after_1s, 1e-3);
  EXPECT_LT(m.max_ee_pos_err_m, 2e-3);
  EXPECT_LT(m.max_ee_eps_err, 1e-2);
  EXPECT_LT(m.target_rate_at_T_plus_2, 1e-3);
}

// With the estimate equal to the truth only the zero-order hold and the capture transient of
// the base remain: the tracking errors are far below those of the 20 % case.
TEST(ClosedLoop, EstimateEqualToTruthTracksCloser) {
  const Metrics exact = run("wang7dof-20.yaml", true);
  const Metrics off = run("wang7dof-20.yaml");
  EXPECT_LT(exact.max_ee_pos_err_m, 0.5 * off.max_ee_pos_err_m);
  EXPECT_LT(exact.max_ee_eps_err, 0.5 * off.max_ee_eps_err);
  // The true target then feels the path's Euler torque (BezierPath::torqueB with the true
  // inertia; independent of the simulation) up to the small feedback: within 2 % on the spin axis.
  EXPECT_NEAR(exact.max_abs_target_torque_T.z(), exact.max_abs_path_torque_true_T.z(),
              0.02 * exact.max_abs_path_torque_true_T.z());
}

// Long after the path (T + 20 s). The paper's law (k_null = 0) leaves the 7-DOF arm's self-motion
// undamped: the target is at rest but the joints keep drifting through the null space at the
// rate they had when the path ended (~2e-3 rad/s here). The null-space damping of
// CoordinationSettings removes that drift and changes nothing in the task (same errors).
TEST(ClosedLoop, NullSpaceDampingStopsTheSelfMotionAfterThePath) {
  const Metrics paper = run("wang7dof-20.yaml", false, true, 20.0, 0.0);
  const Metrics damped = run("wang7dof-20.yaml", false, true, 20.0, 1.0);
  for (const Metrics& m : {paper, damped}) {
    EXPECT_LT(m.target_rate_at_T_plus_2, 1e-4);  // here at T + 20 s
    EXPECT_LT(m.max_ee_pos_err_m, 2e-3);
    EXPECT_LT(m.max_ee_eps_err, 1e-3);
  }
  EXPECT_LT(damped.final_joint_rate, 1e-6);
  EXPECT_LT(damped.final_joint_rate, 1e-3 * paper.final_joint_rate);
  EXPECT_NEAR(damped.max_ee_pos_err_m, paper.max_ee_pos_err_m, 0.05 * paper.max_ee_pos_err_m);
}

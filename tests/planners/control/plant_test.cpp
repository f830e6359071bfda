// The controller against the Bullet plant (grapple_plant: btMultiBody robot, free rigid target,
// contact law and latch), i.e. a truth that is not our model: the target approaches the tip
// sphere at 1 cm/s, touches, the latch closes at maximum compression, and then the participant's
// transition is done by hand: grasp measured on the robot at the latch (graspFromRobot, so the
// end-effector point sits one sphere radius above the grasp point, the tip-sphere offset of
// docs/status.md), detumble plan from the target's attitude and rates at the latch, coordination
// control at control.rate_hz with the estimate. Bullet steps at sim.dt_s (first order).
#include <gtest/gtest.h>

#include <cstdio>

#include "capture_case.hpp"
#include "grapple/control/coordination.hpp"
#include "grapple/detumble/detumble.hpp"
#include "grapple/plant/plant.hpp"

namespace gc = grapple::control;
namespace gd = grapple::detumble;
namespace gm = grapple::model;
namespace gp = grapple::plant;
namespace gt = grapple::control::testing;

TEST(BulletPlant, DetumblesTheLatchedTargetWithTheEstimate) {
  const gt::CaptureCase c = gt::makeCaptureCase("wang7dof-20.yaml");
  ASSERT_LT(c.ik_error, 1e-9);
  gp::Plant plant(c.sc);
  const gm::Model& m = plant.model();
  const double r_tip = plant.tipRadius_m();
  // Target: the paper's attitude and spin, its top face (outward normal +z_T) 0.5 mm below the
  // tip sphere, closing at 1 cm/s along that normal (relative to the end-effector's motion).
  const Eigen::Matrix3d R_IT = gd::rotationZyx(c.phi_s_rad);
  const Eigen::Vector3d z_T = R_IT.col(2);
  const Eigen::Vector3d w_T = grapple::scenario::angularVelocityFromEulerRates(c.phi_s_rad, c.phi_dot_s_rad_s);
  gm::Data d(m);
  gm::forwardKinematics(m, d, c.state);
  const Eigen::Vector3d p_E = gm::pointPose(m, d, c.ee).translation();
  const gm::Vector6d V_E = gm::pointVelocity(m, d, c.ee);
  const Eigen::Vector3d p_G = p_E - (r_tip + 5e-4) * z_T;
  const Eigen::Vector3d p_T = p_G - R_IT * c.sc.target.p_TG_T_m;
  const Eigen::Vector3d v_T = V_E.head<3>() + 0.01 * z_T - w_T.cross(p_G - p_T);
  plant.setRobotState(c.state);
  plant.setTargetState(p_T, Eigen::Quaterniond(R_IT), v_T, w_T);
  for (int k = 0; k < 100 && !plant.latched(); ++k) ASSERT_TRUE(plant.step(0.01)) << plant.fault();
  ASSERT_TRUE(plant.latched());

  // The participant's transition at the first control step after the latch.
  const gm::State s0 = plant.robot().state;
  const gp::TargetMeasurement tm0 = plant.target();
  const Eigen::Vector3d phi0 = gd::eulerZyxFromQuaternion(Eigen::Quaterniond(tm0.X_IT.linear()));
  const Eigen::Vector3d phi_dot0 = gd::eulerRatesFromAngularVelocity(phi0, tm0.w_T_I);
  const gd::GraspGeometry grasp = gd::graspFromRobot(m, c.ee, s0, tm0.X_IT.translation(), phi0);
  gd::DetumbleProblem p = gd::problemFromScenario(c.sc, phi0, phi_dot0);
  p.workspace_ok = gd::makeWorkspaceCheck(c.robot, c.ee, s0, grasp);
  const gd::DetumbleResult plan = gd::solveDetumble(p, gd::optionsFromScenario(c.sc));
  ASSERT_EQ(plan.status, gd::DetumbleStatus::kSolved);
  const gc::CoordinationModel cm(m, c.ee, gc::targetEstimate(c.sc), grasp);
  gc::CoordinationData data(cm);
  const gc::CoordinationSettings set = gc::coordinationSettingsFromScenario(c.sc);
  const gc::CoordinationReference ref{plan.path, s0.q_IB};

  const double period = 1.0 / c.sc.control.rate_hz;
  const int steps = static_cast<int>(std::lround((plan.path.duration_s + 2.0) / period));
  double max_dr = 0.0, max_deps = 0.0, max_wb_after_1s = 0.0;
  Eigen::Vector3d max_tau_T = Eigen::Vector3d::Zero();
  gp::Actuation act;
  act.joint_torque_Nm = Eigen::VectorXd::Zero(m.nj());
  for (int k = 0; k <= steps; ++k) {
    const double t = k * period;
    const gm::State& s = plant.robot().state;
    const gc::CoordinationResult res = gc::coordinationControl(cm, set, ref, data, s, t);
    ASSERT_EQ(res.status, gc::ControlStatus::kOk);
    max_dr = std::max(max_dr, res.e_p_E_I_m.norm());
    max_deps = std::max(max_deps, res.d_eps_E_I.norm());
    if (t >= 1.0) max_wb_after_1s = std::max(max_wb_after_1s, s.w_B_I.norm());
    if (k == steps) break;
    act.base_torque_I_Nm = data.u.segment<3>(3);
    act.joint_torque_Nm = data.u.tail(m.nj());
    plant.setActuation(act);
    ASSERT_TRUE(plant.step(period)) << plant.fault();
    max_tau_T = max_tau_T.cwiseMax(plant.target().euler_torque_T_Nm.cwiseAbs());
  }
  const double w_end = plant.target().w_T_I.norm();
  std::printf("[bullet plant, wang7dof-20] latch at %.3f s, T %.3f s | ee: max |dr| %.3g m, max "
              "|d eps| %.3g | base rate after 1 s max %.3g rad/s | target rate at T+2 %.3g rad/s"
              " | max |tau_T| (%.3g, %.3g, %.3g) N m\n",
              plant.capture()->time_s, plan.path.duration_s, max_dr, max_deps, max_wb_after_1s, w_end,
              max_tau_T.x(), max_tau_T.y(), max_tau_T.z());
  EXPECT_LT(max_dr, 2e-3);
  EXPECT_LT(max_deps, 1e-3);
  EXPECT_LT(max_wb_after_1s, 1e-3);
  EXPECT_LT(w_end, 1e-3);
}

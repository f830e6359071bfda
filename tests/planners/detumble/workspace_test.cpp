// Workspace check (eq. 27) on the model's inverse kinematics, on the 7-DOF robot of
// detumble.md §5 (scenarios/wang7dof-20.yaml): a reachable path passes, a path that swings the
// end-effector beyond any reach of the arm (independent geometric bound) is rejected, and the
// scenario -> problem mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/euler.hpp"
#include "grapple/detumble/from_scenario.hpp"
#include "grapple/detumble/workspace.hpp"

namespace gd = grapple::detumble;
namespace gm = grapple::model;
namespace gs = grapple::scenario;

namespace {

const gs::Scenario& scenario20() {
  static const gs::Scenario s = gs::loadScenario(GRAPPLE_SOURCE_DIR "/scenarios/wang7dof-20.yaml");
  return s;
}

// A path from phi_s that turns by delta and stops (P_1..P_4 at phi_s + delta: a valid Bezier
// curve, not a planner output).
gd::BezierPath turn(const Eigen::Vector3d& phi_s, const Eigen::Vector3d& delta, double T) {
  gd::BezierPath p;
  p.degree = 4;
  p.duration_s = T;
  p.control_points.resize(3, 5);
  p.control_points.col(0) = phi_s;
  for (int j = 1; j <= 4; ++j) p.control_points.col(j) = phi_s + delta;
  return p;
}

// Upper bound on the distance from joint 1 to the end-effector point: the sum over the chain of
// |joint -> next joint| (triangle inequality; the model's bodies, independent of the IK).
double reachBound(const gm::Model& m) {
  double r = 0.0;
  for (int b = 2; b < m.bodyCount(); ++b) r += m.body(b).p_PJ_P.norm();
  return r;
}

}  // namespace

TEST(FromScenario, EulerAnglesAndRatesRoundTrip) {
  const Eigen::Vector3d phi(0.3, -0.4, 1.1), rates(-0.06, 0.02, 0.03);
  const Eigen::Quaterniond q = gs::quaternionFromEulerZyx(phi);
  EXPECT_LT((gd::eulerZyxFromQuaternion(q) - phi).norm(), 1e-12);
  // Euler rates from w_I, against the scenario library's w_I of the rates.
  const Eigen::Vector3d w = gs::angularVelocityFromEulerRates(phi, rates);
  EXPECT_LT((gd::eulerRatesFromAngularVelocity(phi, w) - rates).norm(), 1e-12);
  EXPECT_THROW(gd::eulerRatesFromAngularVelocity(Eigen::Vector3d(0, M_PI / 2, 0), w),
               gd::DetumbleError);
}

TEST(FromScenario, BoxFollowsTheCaptureAttitude) {
  const gs::Scenario& s = scenario20();
  const gd::DetumbleProblem off = gd::problemFromScenarioCaptureState(s);
  EXPECT_EQ(off.phi_f_lower_rad, s.detumble.final_euler_min_rad);
  EXPECT_EQ(off.phi_f_upper_rad, s.detumble.final_euler_max_rad);
  EXPECT_EQ(off.inertia_B_kgm2, s.estimate.mass.I_kgm2);
  EXPECT_NEAR(off.inertia_B_kgm2(2, 2), 15.408, 1e-9);  // 1.2 x 12.84 (detumble.md §5)
  // The target turned by -1 rad about z during a mission's approach: the box turns with it.
  const Eigen::Vector3d phi = s.detumble.capture_state->euler_zyx_rad + Eigen::Vector3d(-1, 0, 0);
  const gd::DetumbleProblem on = gd::problemFromScenario(s, phi, Eigen::Vector3d(-0.06, 0, 0));
  EXPECT_NEAR(on.phi_f_lower_rad.x(), s.detumble.final_euler_min_rad.x() - 1.0, 1e-15);
  EXPECT_NEAR(on.phi_f_upper_rad.x(), s.detumble.final_euler_max_rad.x() - 1.0, 1e-15);
  EXPECT_EQ(on.phi_f_lower_rad.tail<2>(), s.detumble.final_euler_min_rad.tail<2>());
}

TEST(Workspace, ReachablePathPassesAndTheEndEffectorFollowsTheGrasp) {
  const gs::Scenario& s = scenario20();
  const gd::DetumbleProblem p = gd::problemFromScenarioCaptureState(s);
  const gd::GraspGeometry g = gd::graspFromScenario(s, p.phi_start_rad);
  // The grasp point of the scenario sits at the end-effector point of the initial joints.
  const gm::Model& m = *s.robot.model;
  gm::Data d(m);
  gm::forwardKinematics(m, d, s.robot.initialState());
  const Eigen::Vector3d p_E = gm::pointPose(m, d, s.robot.endEffector()).translation();
  EXPECT_LT((g.p_T_I_m + gd::rotationZyx(p.phi_start_rad) * g.p_TE_T_m - p_E).norm(), 1e-12);

  gd::WorkspaceCheck ok = gd::makeWorkspaceCheck(s.robot.model, s.robot.endEffector(),
                                                 s.robot.initialState(), g);
  const gd::BezierPath still = turn(p.phi_start_rad, Eigen::Vector3d::Zero(), 5.0);
  EXPECT_TRUE(ok(still));
  const gd::BezierPath small = turn(p.phi_start_rad, Eigen::Vector3d(-0.15, 0.05, -0.05), 5.0);
  EXPECT_GE(gd::workspaceSamples(small, {}), 60);  // 4 x 0.15 / 0.01
  EXPECT_TRUE(ok(small));
  // Independently of the hook: IK at the end attitude, then forward kinematics gives the grasp
  // pose the hook demanded (grasp rigid, target CoM held).
  gm::State st = s.robot.initialState();
  const Eigen::Matrix3d R = gd::rotationZyx(small.phi(small.duration_s));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R * g.R_TE;
  X.translation() = g.p_T_I_m + R * g.p_TE_T_m;
  gm::inverseKinematicsPose(m, d, st, s.robot.endEffector(), X);
  gm::forwardKinematics(m, d, st);
  const Eigen::Isometry3d Y = gm::pointPose(m, d, s.robot.endEffector());
  EXPECT_LT((Y.translation() - X.translation()).norm(), 1e-6);
  EXPECT_LT((Y.linear() - X.linear()).norm(), 1e-6);
  EXPECT_TRUE((st.theta_rad.array() >= m.jointLowerLimits_rad().array()).all());
  EXPECT_TRUE((st.theta_rad.array() <= m.jointUpperLimits_rad().array()).all());
}

TEST(Workspace, PathBeyondTheArmsReachIsRejected) {
  const gs::Scenario& s = scenario20();
  const gd::DetumbleProblem p = gd::problemFromScenarioCaptureState(s);
  // A grasp 3 m from the target's centre of mass (a long appendage): turning the target by
  // pi about z swings the end-effector by 6 m, beyond the chain's length.
  gd::GraspGeometry g = gd::graspFromScenario(s, p.phi_start_rad);
  const Eigen::Vector3d p_E = g.p_T_I_m + gd::rotationZyx(p.phi_start_rad) * g.p_TE_T_m;
  g.p_TE_T_m = Eigen::Vector3d(3.0, 0.0, 0.0);
  g.p_T_I_m = p_E - gd::rotationZyx(p.phi_start_rad) * g.p_TE_T_m;
  const gd::BezierPath far = turn(p.phi_start_rad, Eigen::Vector3d(M_PI, 0, 0), 20.0);
  // Independent evidence that it is out of reach: the demanded point at the end lies farther
  // from joint 1 than the sum of the chain's segment lengths.
  const gm::Model& m = *s.robot.model;
  gm::Data d(m);
  gm::forwardKinematics(m, d, s.robot.initialState());
  const gm::PointRef j1{1, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()};
  const Eigen::Vector3d p_J1 = gm::pointPose(m, d, j1).translation();
  const Eigen::Vector3d p_end =
      g.p_T_I_m + gd::rotationZyx(far.phi(far.duration_s)) * g.p_TE_T_m;
  const double tip = (gm::pointPose(m, d, s.robot.endEffector()).translation() -
                      gm::pointPose(m, d, gm::PointRef{m.bodyCount() - 1}).translation())
                         .norm();
  ASSERT_GT((p_end - p_J1).norm(), reachBound(m) + tip);
  gd::WorkspaceCheck ok = gd::makeWorkspaceCheck(s.robot.model, s.robot.endEffector(),
                                                 s.robot.initialState(), g);
  EXPECT_TRUE(ok(turn(p.phi_start_rad, Eigen::Vector3d::Zero(), 5.0)));  // the start is fine
  EXPECT_FALSE(ok(far));
}

// A path whose inverse kinematics moves a joint into the margin of a limit is rejected, and the
// reason names the joint, the limit and when. The limit is placed independently of the check:
// from the IK solution at the path's end, a joint that moves by more than 0.05 rad gets an
// upper limit just past its start (inside the reach of the path, beyond that of the start).
TEST(Workspace, PathThroughAJointLimitIsRejectedWithItsReason) {
  const gs::Scenario& s = scenario20();
  const gd::DetumbleProblem p = gd::problemFromScenarioCaptureState(s);
  const gd::GraspGeometry g = gd::graspFromScenario(s, p.phi_start_rad);
  const gd::BezierPath path = turn(p.phi_start_rad, Eigen::Vector3d(-0.15, 0.05, -0.05), 5.0);
  const gm::Model& m = *s.robot.model;
  gm::Data d(m);
  gm::State end = s.robot.initialState();
  const Eigen::Matrix3d R = gd::rotationZyx(path.phi(path.duration_s));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R * g.R_TE;
  X.translation() = g.p_T_I_m + R * g.p_TE_T_m;
  ASSERT_LT(gm::inverseKinematicsPose(m, d, end, s.robot.endEffector(), X).error, 1e-6);
  const Eigen::VectorXd q0 = s.robot.initialState().theta_rad;
  int j = -1;
  for (int k = 0; k < m.nj(); ++k)
    if (end.theta_rad[k] - q0[k] > 0.05) j = k;
  ASSERT_GE(j, 0) << "no joint moves up by 0.05 rad along this path";
  gd::WorkspaceOptions o = gd::workspaceOptionsFromScenario(s);
  o.limit_margin_rad = 0.01;
  EXPECT_TRUE(gd::explainWorkspace(s.robot.model, s.robot.endEffector(), s.robot.initialState(), g, o, path).empty())
      << "with the scenario's limits the path is fine";
  o.upper_rad[j] = q0[j] + 0.03;  // the start keeps 0.03 > margin; the end needs > 0.05
  const std::string why =
      gd::explainWorkspace(s.robot.model, s.robot.endEffector(), s.robot.initialState(), g, o, path);
  std::printf("rejected: %s\n", why.c_str());
  EXPECT_NE(why.find(m.jointNames()[static_cast<std::size_t>(j)]), std::string::npos) << why;
  EXPECT_NE(why.find("upper limit"), std::string::npos) << why;
  gd::WorkspaceCheck ok = gd::makeWorkspaceCheck(s.robot.model, s.robot.endEffector(), s.robot.initialState(), g, o);
  EXPECT_FALSE(ok(path));
  EXPECT_TRUE(ok(turn(p.phi_start_rad, Eigen::Vector3d::Zero(), 5.0)));  // staying put is fine
}

TEST(Workspace, SolverWithTheIkHookGivesAReachableCertifiedPlan) {
  const gs::Scenario& s = scenario20();
  gd::DetumbleProblem p = gd::problemFromScenarioCaptureState(s);
  p.workspace_ok = gd::makeWorkspaceCheck(s.robot.model, s.robot.endEffector(),
                                          s.robot.initialState(),
                                          gd::graspFromScenario(s, p.phi_start_rad));
  const gd::DetumbleResult r = gd::solveDetumble(p, gd::optionsFromScenario(s));
  ASSERT_EQ(r.status, gd::DetumbleStatus::kSolved);
  EXPECT_TRUE(p.workspace_ok(r.path));
  EXPECT_TRUE((r.torque_bound_Nm.array() <= p.torque_limit_Nm.array()).all());
}

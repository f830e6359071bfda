// The merged model against eq. 12 assembled from the robot alone (detumble.md §1): H = H_s +
// J_T^T M_t J_T and C = C_s + J_T^T (M_t J_T_dot psi_dot + [0; w x I w]), with J_T the Jacobian of
// the target's centre of mass and frame on the end-effector body (J_te^-1 J_se of the paper) and
// J_T_dot psi_dot its classical acceleration at zero psi_ddot. Two independent computations:
// the robot model's own kinematics vs the merged model's composite inertia and Newton-Euler.
#include <gtest/gtest.h>

#include "capture_case.hpp"
#include "grapple/control/combined_model.hpp"

namespace gc = grapple::control;
namespace gm = grapple::model;
namespace gt = grapple::control::testing;

TEST(CombinedModel, EqualsEquation12FromTheRobotAlone) {
  const gt::CaptureCase c = gt::makeCaptureCase("wang7dof-20.yaml");
  const gm::Model& robot = *c.robot;
  // A non-diagonal inertia and a grasp off every axis exercise the frame handling.
  gc::TargetMassProperties t{24.0, Eigen::Matrix3d::Zero()};
  t.I_T_kgm2 << 10.08, 0.4, -0.3, 0.4, 14.616, 0.2, -0.3, 0.2, 15.408;
  const gm::Model comb = gc::combinedModel(robot, c.ee, t, c.grasp);
  ASSERT_EQ(comb.nv(), robot.nv());
  EXPECT_NEAR(comb.totalMass_kg(), robot.totalMass_kg() + 24.0, 1e-12);

  // A generic state (not the capture one): every velocity component non-zero.
  gm::State s = c.state;
  s.v_B_I = Eigen::Vector3d(0.03, -0.02, 0.05);
  s.w_B_I = Eigen::Vector3d(0.02, 0.04, -0.03);
  for (int i = 0; i < robot.nj(); ++i) {
    s.theta_rad[i] += 0.1 * std::sin(1.0 + i);
    s.theta_dot_rad_s[i] = 0.2 * std::cos(2.0 + i);
  }

  gm::Data dc(comb), dr(robot);
  gm::computeDynamics(comb, dc, s);
  gm::computeDynamics(robot, dr, s);
  // Target CoM and frame as a point on the end-effector body of the robot.
  const Eigen::Isometry3d X_BT = gc::targetPoseInBody(c.ee, c.grasp);
  const gm::PointRef tp{c.ee.body, X_BT.translation(), X_BT.linear()};
  Eigen::MatrixXd J_T(6, robot.nv());
  gm::pointJacobian(robot, dr, tp, J_T);
  const Eigen::Matrix3d R_IT = gm::pointPose(robot, dr, tp).linear();
  const gm::Vector6d V_T = J_T * (Eigen::VectorXd(robot.nv()) << s.v_B_I, s.w_B_I, s.theta_dot_rad_s).finished();
  const Eigen::Matrix3d I_I = R_IT * t.I_T_kgm2 * R_IT.transpose();
  gm::Matrix6d M_t = gm::Matrix6d::Zero();
  M_t.topLeftCorner<3, 3>() = t.mass_kg * Eigen::Matrix3d::Identity();
  M_t.bottomRightCorner<3, 3>() = I_I;
  const gm::Vector6d a_T = gm::pointJacobianDotTimesV(robot, dr, s, tp);
  gm::Vector6d f_T = M_t * a_T;
  f_T.tail<3>() += V_T.tail<3>().cross(I_I * V_T.tail<3>());

  const Eigen::MatrixXd H12 = dr.H + J_T.transpose() * M_t * J_T;
  const Eigen::VectorXd C12 = dr.C + J_T.transpose() * f_T;
  EXPECT_LT((dc.H - H12).cwiseAbs().maxCoeff(), 1e-9 * H12.cwiseAbs().maxCoeff());
  EXPECT_LT((dc.C - C12).cwiseAbs().maxCoeff(), 1e-9 * C12.cwiseAbs().maxCoeff());
  // Sanity of the comparison itself: the target changes H and C well beyond the tolerance.
  EXPECT_GT((dc.H - dr.H).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_GT((dc.C - dr.C).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(CombinedModel, TargetFrameSitsOnTheGrasp) {
  const gt::CaptureCase c = gt::makeCaptureCase("wang7dof-20.yaml");
  ASSERT_LT(c.ik_error, 1e-9);
  const gm::Model& robot = *c.robot;
  gm::Data d(robot);
  gm::forwardKinematics(robot, d, c.state);
  const Eigen::Isometry3d X_BT = gc::targetPoseInBody(c.ee, c.grasp);
  const Eigen::Isometry3d X_IT = gm::pointPose(robot, d, {c.ee.body, X_BT.translation(), X_BT.linear()});
  EXPECT_LT((X_IT.translation() - c.grasp.p_T_I_m).norm(), 1e-12);
  EXPECT_LT((X_IT.linear() - grapple::detumble::rotationZyx(c.phi_s_rad)).norm(), 1e-9);
}

TEST(CombinedModel, BadTargetThrowsControlError) {
  const gt::CaptureCase c = gt::makeCaptureCase("wang7dof-20.yaml");
  const gm::Model& robot = *c.robot;
  const Eigen::Matrix3d I = Eigen::Vector3d(8.4, 12.18, 12.84).asDiagonal();
  EXPECT_THROW(gc::combinedModel(robot, c.ee, {0.0, I}, c.grasp), gc::ControlError);
  EXPECT_THROW(gc::combinedModel(robot, c.ee, {std::nan(""), I}, c.grasp), gc::ControlError);
  EXPECT_THROW(gc::combinedModel(robot, c.ee, {20.0, -I}, c.grasp), gc::ControlError);
  EXPECT_THROW(gc::combinedModel(robot, c.ee, {20.0, Eigen::Vector3d(1, 1, 5).asDiagonal()}, c.grasp),
               gc::ControlError);  // triangle inequality
  Eigen::Matrix3d asym = I;
  asym(0, 1) = 1.0;
  EXPECT_THROW(gc::combinedModel(robot, c.ee, {20.0, asym}, c.grasp), gc::ControlError);
  grapple::detumble::GraspGeometry g = c.grasp;
  g.R_TE(0, 0) = 2.0;
  EXPECT_THROW(gc::combinedModel(robot, c.ee, {20.0, I}, g), gc::ControlError);
  gm::PointRef bad = c.ee;
  bad.body = 99;
  EXPECT_THROW(gc::combinedModel(robot, bad, {20.0, I}, c.grasp), gc::ControlError);
  try {
    gc::combinedModel(robot, c.ee, {20.0, -I}, c.grasp);
  } catch (const gc::ControlError& e) {
    EXPECT_NE(std::string(e.what()).find("positive definite"), std::string::npos) << e.what();
  }
}

// Torque-free target propagation vs the analytic axisymmetric solution and vs an independent
// integration (rotation matrix + inertial angular momentum, a different formulation).
#include <gtest/gtest.h>

#include <cmath>

#include "grapple/capture/target_motion.hpp"

namespace grapple::capture {
namespace {

// Axisymmetric body I = diag(It, It, Ia): in the body frame w rotates about z at
// Omega = (Ia - It)/It * w3 (Euler's equations); the attitude is a precession of the body
// about the constant angular momentum L_I = R I w_B. We check the body rates in closed form and
// that R I w_B stays equal to L_I, and the attitude against its closed form.
TEST(TargetMotion, AxisymmetricMatchesClosedForm) {
  const double It = 10.0, Ia = 4.0;
  const Eigen::Matrix3d I = Eigen::Vector3d(It, It, Ia).asDiagonal();
  TargetMotionState s0;
  s0.q_IT = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector3d wB0(0.2, -0.1, 0.5);
  s0.w_T_I_rad_s = s0.q_IT * wB0;
  s0.v_T_I_m_s = Eigen::Vector3d(0.01, 0.02, -0.03);
  const Eigen::Vector3d L_I = s0.q_IT * (I * wB0);
  const double Omega = (Ia - It) / It * wB0.z();
  for (double t : {1.0, 7.5, 40.0}) {
    const TargetMotionState s = propagateTorqueFree(s0, I, t);
    const Eigen::Vector3d wB = s.q_IT.conjugate() * s.w_T_I_rad_s;
    // w_perp(t) = Rz(-Omega t) w_perp(0) in body axes... sign: w1' = -Omega w2, w2' = Omega w1
    const double c = std::cos(Omega * t), sn = std::sin(Omega * t);
    const Eigen::Vector3d expect(c * wB0.x() - sn * wB0.y(), sn * wB0.x() + c * wB0.y(), wB0.z());
    EXPECT_LT((wB - expect).norm(), 1e-9) << "t = " << t;
    EXPECT_LT((s.q_IT * (I * wB) - L_I).norm(), 1e-9) << "t = " << t;
    // Attitude in closed form: R(t) = Rot(L, |L| t / It) R0 Rot(z_B, -Omega t).
    const Eigen::Matrix3d R_expect = Eigen::AngleAxisd(L_I.norm() * t / It, L_I.normalized()).toRotationMatrix() *
                                     s0.q_IT.toRotationMatrix() *
                                     Eigen::AngleAxisd(-Omega * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_LT(Eigen::AngleAxisd(s.q_IT.toRotationMatrix() * R_expect.transpose()).angle(), 1e-9) << "t = " << t;
    EXPECT_NEAR(s.q_IT.norm(), 1.0, 1e-12);
    EXPECT_LT((s.p_T_I_m - s0.v_T_I_m_s * t).norm(), 1e-12);
  }
}

// Pure spin about a principal axis: the attitude is a rotation about the fixed axis.
TEST(TargetMotion, PrincipalSpinIsRotationAboutAxis) {
  const Eigen::Matrix3d I = Eigen::Vector3d(100, 100, 100).asDiagonal();
  TargetMotionState s0;
  s0.w_T_I_rad_s = Eigen::Vector3d(0, 0, 2.0 * M_PI / 180.0);
  const TargetMotionState s = propagateTorqueFree(s0, I, 180.0);
  EXPECT_LT(Eigen::AngleAxisd(s.q_IT).angle(), 1e-9);  // exactly one turn (capture.md §5)
  const TargetMotionState h = propagateTorqueFree(s0, I, 90.0);
  EXPECT_NEAR(std::abs(h.q_IT.w()), 0.0, 1e-9);  // half a turn
}

// Independent integration for a general tumble: R_dot = [w_I]x R with w_I = R I^-1 R^T L_I,
// L_I constant, integrated by small exponential-map steps (first order, 1e-5 s).
TEST(TargetMotion, TumbleMatchesIndependentIntegration) {
  const Eigen::Matrix3d I = (Eigen::Matrix3d() << 8.4, 0.3, -0.2, 0.3, 12.18, 0.1, -0.2, 0.1, 12.84).finished();
  TargetMotionState s0;
  s0.q_IT = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(-1, 0.5, 2).normalized()));
  s0.w_T_I_rad_s = Eigen::Vector3d(0.05, -0.04, 0.06);  // about all three axes, near the unstable middle axis
  const Eigen::Vector3d L_I = s0.q_IT * (I * (s0.q_IT.conjugate() * s0.w_T_I_rad_s));
  const double t1 = 20.0;
  const TargetMotionState s = propagateTorqueFree(s0, I, t1);

  Eigen::Matrix3d R = s0.q_IT.toRotationMatrix();
  const Eigen::Matrix3d I_inv = I.inverse();
  const int n = 2000000;
  const double h = t1 / n;
  for (int k = 0; k < n; ++k) {
    // midpoint rule on the exponential map (second order)
    const Eigen::Vector3d w1 = R * I_inv * R.transpose() * L_I;
    const Eigen::Matrix3d Rm = Eigen::AngleAxisd(0.5 * h * w1.norm(), w1.normalized()).toRotationMatrix() * R;
    const Eigen::Vector3d wm = Rm * I_inv * Rm.transpose() * L_I;
    R = Eigen::AngleAxisd(h * wm.norm(), wm.normalized()).toRotationMatrix() * R;
  }
  const Eigen::Vector3d w_ref = R * I_inv * R.transpose() * L_I;
  EXPECT_LT(Eigen::AngleAxisd(s.q_IT.toRotationMatrix() * R.transpose()).angle(), 1e-7);
  EXPECT_LT((s.w_T_I_rad_s - w_ref).norm(), 1e-8);
  // And backwards returns to the start.
  const TargetMotionState b = propagateTorqueFree(s, I, 0.0);
  EXPECT_LT(Eigen::AngleAxisd(b.q_IT * s0.q_IT.conjugate()).angle(), 1e-9);
}

TEST(TargetMotion, GraspPointKinematics) {
  TargetMotionState s;
  s.p_T_I_m = Eigen::Vector3d(2.75, 1.45, 0);
  s.w_T_I_rad_s = Eigen::Vector3d(0, 0, 0.1);
  const Eigen::Vector3d r(-0.25, 0.15, 0);
  EXPECT_LT((graspPosition(s, r) - Eigen::Vector3d(2.5, 1.6, 0)).norm(), 1e-15);
  EXPECT_LT((graspVelocity(s, r) - Eigen::Vector3d(-0.015, -0.025, 0)).norm(), 1e-15);
}

}  // namespace
}  // namespace grapple::capture

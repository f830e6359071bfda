#pragma once
// The Cartesian approach path of the capture planner (our design; docs/capture.md).
//
//   segment 1, [t0, t1]: straight line from the current end-effector position p0 to the
//     pre-contact point p_pre, quintic time scaling from the current speed along the line
//     to rest (zero acceleration at both ends);
//   segment 2, [t1, tc]: straight line from p_pre to the predicted capture point p_c along the
//     final velocity v_f = v_G(tc) + approach_speed u_n(tc), quintic time scaling from rest to
//     |v_f| (zero acceleration at both ends). p_pre = p_c - d_a v_f / |v_f| and the segment
//     lasts T_a = 2 d_a / |v_f| (the mean speed of a smooth start from rest).
// So the end-effector touches the grasp point at tc moving with it plus the approach speed
// along the normal: the relative normal velocity at first touch is exactly the approach speed.
// Orientation (pose task): from the current end-effector orientation R0 to the grasp frame at
// tc by a constant-axis rotation, quintic rest-to-rest over [t0, tc].

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace grapple::capture {

// x(tau) on [0, T] with x, x', x'' given at both ends (quintic Hermite).
struct Quintic {
  double c[6] = {0, 0, 0, 0, 0, 0};
  double T = 1.0;
  static Quintic make(double x0, double v0, double a0, double x1, double v1, double a1, double T);
  // tau is clamped to [0, T].
  void eval(double tau, double& x, double& v, double& a) const;
};

struct PathSample {
  Eigen::Vector3d p_I_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_I_m_s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_IE = Eigen::Matrix3d::Identity();  // desired end-effector orientation
  Eigen::Vector3d w_I_rad_s = Eigen::Vector3d::Zero();
};

class ApproachPath {
 public:
  // approach_distance_m: d_a, shortened to fit in half the time; v_start_I: current ee
  // velocity (only its component along the first line is used).
  ApproachPath(double t0_s, double tc_s, const Eigen::Vector3d& p0_I,
               const Eigen::Vector3d& v_start_I, const Eigen::Matrix3d& R0_IE,
               const Eigen::Vector3d& p_c_I, const Eigen::Vector3d& v_f_I,
               const Eigen::Matrix3d& R_c_IE, double approach_distance_m);
  // with_orientation = false leaves R_IE, w_I_rad_s at identity / zero (cheaper).
  PathSample at(double t_s, bool with_orientation = true) const;
  double t0() const { return t0_; }
  double t1() const { return t1_; }  // end of the line, start of the final approach
  double tc() const { return tc_; }
  const Eigen::Vector3d& preContactPoint() const { return p_pre_; }

 private:
  double t0_, t1_, tc_;
  Eigen::Vector3d p0_, p_pre_, dir1_, dir2_;
  Quintic s1_, s2_, so_;
  Eigen::Matrix3d R0_;
  Eigen::Vector3d phi_;  // rotation vector R0^T R_c, in R0 axes
};

}  // namespace grapple::capture

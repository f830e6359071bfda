#pragma once
// The detumbling path of detumble.md §2 (eq. 14-20): each Z-Y-X Euler angle a Bezier curve of
// degree m in normalized time s = t / T. Fixed maximum size so copies never allocate.
#include <Eigen/Core>

namespace grapple::detumble {

inline constexpr int kMinDegree = 4;
inline constexpr int kMaxDegree = 16;

// 3 rows (alpha, beta, gamma), degree + 1 columns P_0 .. P_m [rad].
using ControlPoints = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxDegree + 1>;

// Binomial coefficient C(n, k) as a double (0 outside 0 <= k <= n).
double binomial(int n, int k);

// Fills out[0..n] with the Bernstein polynomials B_j^n(s), j = 0..n (de Casteljau recurrence).
void bernsteinBasis(int n, double s, double* out);

struct BezierPath {
  int degree = kMinDegree;
  double duration_s = 0.0;       // T
  ControlPoints control_points;  // 3 x (degree + 1) [rad]

  // Euler angles and their time derivatives at time t [s]. t is clamped to [0, T]; after T the
  // target is at rest at P_m (every derivative zero), before 0 the path starts at s = 0.
  Eigen::Vector3d phi(double t) const;       // [rad]
  Eigen::Vector3d phiDot(double t) const;    // [rad/s]   (1/T) dphi/ds      (eq. 15)
  Eigen::Vector3d phiDdot(double t) const;   // [rad/s^2] (1/T^2) d2phi/ds2  (eq. 16)
  Eigen::Vector3d phiDddot(double t) const;  // [rad/s^3]

  // Target angular velocity / acceleration in the inertial frame: w_I = J_phi phi_dot,
  // w_dot_I = J_phi_dot phi_dot + J_phi phi_ddot (detumble.md §2).
  Eigen::Vector3d wI(double t) const;
  Eigen::Vector3d wDotI(double t) const;
  // The same in the target (body) frame: w_B = R^T w_I, w_dot_B = R^T w_dot_I.
  Eigen::Vector3d wB(double t) const;
  Eigen::Vector3d wDotB(double t) const;

  // Torque on the target in its own frame, tau_B = I w_dot_B + w_B x I w_B (eq. 13 in the body
  // frame); the end-effector applies -tau_B. inertia_B is the (estimated) body-frame inertia.
  Eigen::Vector3d torqueB(double t, const Eigen::Matrix3d& inertia_B_kgm2) const;

  // k-th derivative with respect to s (not t) at normalized time s in [0, 1], k = 0..3.
  Eigen::Vector3d derivativeS(int k, double s) const;
};

}  // namespace grapple::detumble

#include "grapple/capture/path.hpp"

#include <algorithm>
#include <cmath>

namespace grapple::capture {

Quintic Quintic::make(double x0, double v0, double a0, double x1, double v1, double a1, double T) {
  Quintic q;
  q.T = T;
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const double h = x1 - x0;
  q.c[0] = x0;
  q.c[1] = v0;
  q.c[2] = 0.5 * a0;
  q.c[3] = (20.0 * h - (8.0 * v1 + 12.0 * v0) * T - (3.0 * a0 - a1) * T2) / (2.0 * T3);
  q.c[4] = (-30.0 * h + (14.0 * v1 + 16.0 * v0) * T + (3.0 * a0 - 2.0 * a1) * T2) / (2.0 * T4);
  q.c[5] = (12.0 * h - 6.0 * (v1 + v0) * T + (a1 - a0) * T2) / (2.0 * T5);
  return q;
}

void Quintic::eval(double tau, double& x, double& v, double& a) const {
  const double t = std::clamp(tau, 0.0, T);
  x = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
  v = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
  a = 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
}

ApproachPath::ApproachPath(double t0, double tc, const Eigen::Vector3d& p0,
                           const Eigen::Vector3d& v_start, const Eigen::Matrix3d& R0,
                           const Eigen::Vector3d& p_c, const Eigen::Vector3d& v_f,
                           const Eigen::Matrix3d& R_c, double d_a)
    : t0_(t0), tc_(tc), p0_(p0), R0_(R0) {
  const double T = tc - t0;
  const double speed = v_f.norm();
  dir2_ = speed > 0.0 ? Eigen::Vector3d(v_f / speed) : Eigen::Vector3d::Zero();
  double Ta = speed > 0.0 ? 2.0 * d_a / speed : 0.0;
  if (Ta > 0.5 * T) {  // short plans: the final approach takes at most half the time
    Ta = 0.5 * T;
    d_a = 0.5 * speed * Ta;
  }
  t1_ = tc - Ta;
  p_pre_ = p_c - d_a * dir2_;
  const Eigen::Vector3d line = p_pre_ - p0;
  const double L = line.norm();
  dir1_ = L > 1e-12 ? Eigen::Vector3d(line / L) : Eigen::Vector3d::Zero();
  const double T1 = t1_ - t0;
  s1_ = Quintic::make(0.0, dir1_.dot(v_start), 0.0, L, 0.0, 0.0, std::max(T1, 1e-9));
  s2_ = Quintic::make(0.0, 0.0, 0.0, d_a, speed, 0.0, std::max(Ta, 1e-9));
  const Eigen::AngleAxisd aa(R0.transpose() * R_c);
  phi_ = aa.angle() * aa.axis();
  so_ = Quintic::make(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, std::max(T, 1e-9));
}

PathSample ApproachPath::at(double t, bool with_orientation) const {
  PathSample out;
  double x, v, a;
  if (t <= t1_) {
    s1_.eval(t - t0_, x, v, a);
    out.p_I_m = p0_ + x * dir1_;
    out.v_I_m_s = v * dir1_;
  } else {
    s2_.eval(t - t1_, x, v, a);
    out.p_I_m = p_pre_ + x * dir2_;
    out.v_I_m_s = v * dir2_;
  }
  if (!with_orientation) return out;
  so_.eval(t - t0_, x, v, a);
  out.R_IE = R0_ * Eigen::AngleAxisd(x * phi_.norm(), phi_.norm() > 0 ? Eigen::Vector3d(phi_.normalized()) : Eigen::Vector3d::UnitX()).toRotationMatrix();
  out.w_I_rad_s = R0_ * phi_ * v;  // exp(x phi) phi = phi: the axis is fixed
  return out;
}

}  // namespace grapple::capture

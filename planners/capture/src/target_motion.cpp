#include "grapple/capture/target_motion.hpp"

#include <cmath>

namespace grapple::capture {
namespace {

// Derivative of x = [q (w,x,y,z); w_T_T] under Euler's equations.
using Vec7 = Eigen::Matrix<double, 7, 1>;

Vec7 derivative(const Vec7& x, const Eigen::Matrix3d& I, const Eigen::Matrix3d& I_inv) {
  const Eigen::Quaterniond q(x[0], x[1], x[2], x[3]);
  const Eigen::Vector3d w = x.tail<3>();
  const Eigen::Quaterniond wq(0.0, w.x(), w.y(), w.z());
  const Eigen::Quaterniond qd = q * wq;  // 2 q_dot = q (x) [0, w_body]
  Vec7 d;
  d[0] = 0.5 * qd.w();
  d[1] = 0.5 * qd.x();
  d[2] = 0.5 * qd.y();
  d[3] = 0.5 * qd.z();
  d.tail<3>() = I_inv * (-w.cross(I * w));  // Euler's equations, torque free
  return d;
}

}  // namespace

TargetMotionState propagateTorqueFree(const TargetMotionState& s0, const Eigen::Matrix3d& I,
                                      double t1_s, const PropagationOptions& options) {
  TargetMotionState out = s0;
  const double span = t1_s - s0.time_s;
  out.time_s = t1_s;
  out.p_T_I_m = s0.p_T_I_m + s0.v_T_I_m_s * span;
  if (span == 0.0) return out;
  const int steps = static_cast<int>(std::ceil(std::abs(span) / options.max_step_s - 1e-9));
  const double h = span / std::max(steps, 1);
  const Eigen::Matrix3d I_inv = I.inverse();
  Vec7 x;
  const Eigen::Quaterniond q0 = s0.q_IT.normalized();
  x << q0.w(), q0.x(), q0.y(), q0.z(), q0.toRotationMatrix().transpose() * s0.w_T_I_rad_s;
  for (int k = 0; k < std::max(steps, 1); ++k) {
    const Vec7 k1 = derivative(x, I, I_inv);
    const Vec7 k2 = derivative(x + 0.5 * h * k1, I, I_inv);
    const Vec7 k3 = derivative(x + 0.5 * h * k2, I, I_inv);
    const Vec7 k4 = derivative(x + h * k3, I, I_inv);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    x.head<4>().normalize();  // stay on the unit sphere
  }
  out.q_IT = Eigen::Quaterniond(x[0], x[1], x[2], x[3]);
  out.w_T_I_rad_s = out.q_IT.toRotationMatrix() * x.tail<3>();
  return out;
}

Eigen::Vector3d graspPosition(const TargetMotionState& s, const Eigen::Vector3d& p_TG_T_m) {
  return s.p_T_I_m + s.q_IT * p_TG_T_m;
}

Eigen::Vector3d graspVelocity(const TargetMotionState& s, const Eigen::Vector3d& p_TG_T_m) {
  return s.v_T_I_m_s + s.w_T_I_rad_s.cross(s.q_IT * p_TG_T_m);
}

}  // namespace grapple::capture

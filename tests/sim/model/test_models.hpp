// Shared helpers for the model tests: robot paths, random states, a tiny branched inline model.
#pragma once

#include <grapple/model/model.hpp>
#include <random>
#include <string>

namespace grapple::model::test {

inline std::string robotPath(const std::string& name) {
  return std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/robots/" + name;
}

inline Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

// Random configuration within the joint limits (clipped to +-pi), random velocities.
inline State randomState(const Model& m, std::mt19937& rng, double vel_scale = 0.5) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State s = m.zeroState();
  s.p_B_I = Eigen::Vector3d(u(rng), u(rng), u(rng));
  s.q_IB = Eigen::Quaterniond(randomRotation(rng));
  s.v_B_I = vel_scale * Eigen::Vector3d(u(rng), u(rng), u(rng));
  s.w_B_I = vel_scale * Eigen::Vector3d(u(rng), u(rng), u(rng));
  for (int k = 0; k < m.nj(); ++k) {
    const double lo = std::max(-3.1, m.jointLowerLimits_rad()[k]);
    const double hi = std::min(3.1, m.jointUpperLimits_rad()[k]);
    s.theta_rad[k] = lo + (hi - lo) * 0.5 * (u(rng) + 1.0);
    s.theta_dot_rad_s[k] = vel_scale * u(rng);
  }
  return s;
}

inline Eigen::Isometry3d pose(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

inline Inertia inertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& R, const Eigen::Vector3d& diag) {
  Inertia in;
  in.mass_kg = m;
  in.c_m = c;
  in.I_c_kgm2 = R * diag.asDiagonal() * R.transpose();  // non-diagonal in the link frame
  return in;
}

// A branched tree with everything our robots do not exercise: base CoM away from the base
// frame, non-diagonal inertias, rotated joint origins, tilted axes, a fixed link with mass that
// is merged into its parent, and a joint mounted on a merged link.
inline Model branchedModel() {
  std::mt19937 rng(7);
  ModelBuilder b("branched");
  b.setBase("base", inertia(30.0, {0.1, -0.05, 0.2}, randomRotation(rng), {3.0, 4.0, 5.0}));
  b.addRevolute("j1", "base", pose({0.5, 0.1, 0.0}, randomRotation(rng)), {0.3, 1.0, -0.2}, "l1",
                inertia(2.0, {0.2, 0.0, 0.05}, randomRotation(rng), {0.05, 0.2, 0.22}));
  b.addRevolute("j2", "l1", pose({0.4, 0.0, 0.1}, randomRotation(rng)), {0.0, 0.0, 1.0}, "l2",
                inertia(1.5, {0.15, 0.02, 0.0}, randomRotation(rng), {0.02, 0.1, 0.11}), -2.0, 2.0, 30.0);
  b.addFixed("f2", "l2", pose({0.3, 0.0, 0.0}, randomRotation(rng)), "l2tip",
             inertia(0.5, {0.02, 0.01, 0.0}, randomRotation(rng), {0.004, 0.005, 0.006}));
  b.addRevolute("j3", "l2tip", pose({0.1, 0.05, 0.0}, randomRotation(rng)), {1.0, 0.2, 0.0}, "l3",
                inertia(0.8, {0.1, 0.0, 0.0}, randomRotation(rng), {0.01, 0.03, 0.035}));
  b.addFixed("fee", "l3", pose({0.2, 0.0, 0.0}, randomRotation(rng)), "ee");
  b.addRevolute("j4", "base", pose({-0.4, 0.3, 0.1}, randomRotation(rng)), {0.0, 1.0, 0.0}, "m1",
                inertia(3.0, {0.0, 0.2, 0.0}, randomRotation(rng), {0.1, 0.05, 0.12}));
  b.addCollisionSphere("ee", {0.0, 0.0, 0.01}, 0.02);
  return b.finalize();
}

}  // namespace grapple::model::test

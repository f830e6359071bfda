// Bezier path (detumble.md §2): boundary conditions, derivatives and torques against finite
// differences of the attitude path (independent of the Euler-rate matrices).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "grapple/detumble/bezier_path.hpp"
#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/euler.hpp"
#include "grapple/detumble/paper_cases.hpp"

namespace gd = grapple::detumble;

namespace {

Eigen::VectorXd randomDesign(const gd::DetumbleProblem& p, std::mt19937_64& rng) {
  const int n = gd::designSize(p.degree);
  Eigen::VectorXd lo(n), hi(n), x(n);
  gd::designBox(p, lo, hi);
  for (int i = 0; i < n; ++i) x(i) = lo(i) + (hi(i) - lo(i)) * double(rng() >> 11) * 0x1.0p-53;
  return x;
}

gd::DetumbleProblem heavyWithFullInertia(int degree) {
  gd::DetumbleProblem p = gd::paperCase("heavy");
  p.degree = degree;
  // A full (non-diagonal) symmetric positive definite inertia exercises every coupling term.
  p.inertia_B_kgm2 << 18.45, 1.2, -0.7, 1.2, 30.18, 2.1, -0.7, 2.1, 32.84;
  return p;
}

Eigen::Vector3d vee(const Eigen::Matrix3d& S) {
  return Eigen::Vector3d(0.5 * (S(2, 1) - S(1, 2)), 0.5 * (S(0, 2) - S(2, 0)),
                         0.5 * (S(1, 0) - S(0, 1)));
}

}  // namespace

TEST(Bernstein, PartitionOfUnityAndBinomialForm) {
  double b[gd::kMaxDegree + 1];
  for (int n : {1, 4, 7, 16})
    for (double s : {0.0, 0.13, 0.5, 0.91, 1.0}) {
      gd::bernsteinBasis(n, s, b);
      double sum = 0.0;
      for (int j = 0; j <= n; ++j) {
        double c = 1.0;
        for (int i = 1; i <= j; ++i) c = c * (n - j + i) / i;
        EXPECT_NEAR(b[j], c * std::pow(1 - s, n - j) * std::pow(s, j), 1e-14);
        sum += b[j];
      }
      EXPECT_NEAR(sum, 1.0, 1e-14);
    }
}

TEST(BezierPath, BoundaryConditionsHoldForSeveralDegrees) {
  std::mt19937_64 rng(7);
  for (int m : {4, 5, 6, 8, 11, 16}) {
    gd::DetumbleProblem p = heavyWithFullInertia(m);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd x = randomDesign(p, rng);
      const double T = 2.0 + 3.0 * trial;
      const gd::BezierPath path = gd::makePath(p, x, T);
      ASSERT_EQ(path.control_points.cols(), m + 1);
      EXPECT_LT((path.phi(0.0) - p.phi_start_rad).cwiseAbs().maxCoeff(), 1e-12) << m;
      EXPECT_LT((path.phiDot(0.0) - p.phi_dot_start_rad_s).cwiseAbs().maxCoeff(), 1e-12) << m;
      EXPECT_LT((path.phi(T) - x.head<3>()).cwiseAbs().maxCoeff(), 1e-12) << m;
      EXPECT_LT(path.phiDot(T).cwiseAbs().maxCoeff(), 1e-12) << m;
      EXPECT_LT(path.phiDdot(T).cwiseAbs().maxCoeff(), 1e-12) << m;
      // Also from just inside the end (the clamp after T returns exact zeros by definition).
      EXPECT_LT(path.derivativeS(1, 1.0).cwiseAbs().maxCoeff(), 1e-12) << m;
      EXPECT_LT(path.derivativeS(2, 1.0).cwiseAbs().maxCoeff(), 1e-12) << m;
    }
  }
}

TEST(BezierPath, ZeroInnerOffsetsReproduceTheQuartic) {
  gd::DetumbleProblem q = heavyWithFullInertia(4);
  const Eigen::Vector3d phi_f(-0.3, -0.5, 0.6);
  const gd::BezierPath quartic = gd::makePath(q, phi_f, 9.0);
  for (int m : {5, 8, 16}) {
    gd::DetumbleProblem p = heavyWithFullInertia(m);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(gd::designSize(m));
    x.head<3>() = phi_f;
    const gd::BezierPath elevated = gd::makePath(p, x, 9.0);
    for (double t = 0.0; t <= 9.0; t += 0.37) {
      EXPECT_LT((elevated.phi(t) - quartic.phi(t)).norm(), 1e-13);
      EXPECT_LT((elevated.phiDdot(t) - quartic.phiDdot(t)).norm(), 1e-13);
    }
  }
}

TEST(BezierPath, TimeDerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(11);
  for (int m : {4, 7}) {
    gd::DetumbleProblem p = heavyWithFullInertia(m);
    const gd::BezierPath path = gd::makePath(p, randomDesign(p, rng), 6.5);
    const double h = 1e-5;
    for (double t = 0.3; t < 6.3; t += 0.71) {
      EXPECT_LT((path.phiDot(t) - (path.phi(t + h) - path.phi(t - h)) / (2 * h)).norm(), 1e-9);
      EXPECT_LT((path.phiDdot(t) - (path.phiDot(t + h) - path.phiDot(t - h)) / (2 * h)).norm(),
                1e-9);
      EXPECT_LT((path.phiDddot(t) - (path.phiDdot(t + h) - path.phiDdot(t - h)) / (2 * h)).norm(),
                1e-9);
    }
  }
}

TEST(Euler, RateMatrixDerivativeMatchesFiniteDifferences) {
  const Eigen::Vector3d phi(0.3, -0.7, 1.1), phi_dot(0.2, -0.4, 0.9);
  const double h = 1e-6;
  const Eigen::Matrix3d fd =
      (gd::eulerRateToInertial(phi + h * phi_dot) - gd::eulerRateToInertial(phi - h * phi_dot)) /
      (2 * h);
  EXPECT_LT((gd::eulerRateToInertialDot(phi, phi_dot) - fd).norm(), 1e-9);
  // J_phi phi_dot is the inertial rate of R: [w_I]x = R_dot R^T.
  const Eigen::Matrix3d Rdot =
      (gd::rotationZyx(phi + h * phi_dot) - gd::rotationZyx(phi - h * phi_dot)) / (2 * h);
  const Eigen::Vector3d w_I = vee(Rdot * gd::rotationZyx(phi).transpose());
  EXPECT_LT((gd::eulerRateToInertial(phi) * phi_dot - w_I).norm(), 1e-9);
  EXPECT_LT((gd::rotationZyx(phi).transpose() * gd::rotationZyx(phi) - Eigen::Matrix3d::Identity())
                .norm(),
            1e-14);
}

TEST(BezierPath, BodyTorqueMatchesFiniteDifferencesOfTheAttitude) {
  // w_B from R^T R_dot and w_dot_B from differences of it, using only R(phi(t)).
  std::mt19937_64 rng(5);
  for (int m : {4, 6}) {
    gd::DetumbleProblem p = heavyWithFullInertia(m);
    const gd::BezierPath path = gd::makePath(p, randomDesign(p, rng), 4.0);
    const auto R = [&](double t) { return gd::rotationZyx(path.phi(t)); };
    const double h = 1e-4;
    const auto wB_fd = [&](double t) {
      return vee(R(t).transpose() * (R(t + h) - R(t - h)) / (2 * h));
    };
    for (double t = 0.25; t < 3.8; t += 0.33) {
      const Eigen::Vector3d w = wB_fd(t);
      const Eigen::Vector3d wd = (wB_fd(t + h) - wB_fd(t - h)) / (2 * h);
      EXPECT_LT((path.wB(t) - w).norm(), 1e-8 * (1 + w.norm()));
      EXPECT_LT((path.wDotB(t) - wd).norm(), 1e-6);
      const Eigen::Vector3d tau_fd = p.inertia_B_kgm2 * wd + w.cross(p.inertia_B_kgm2 * w);
      const Eigen::Vector3d tau = path.torqueB(t, p.inertia_B_kgm2);
      EXPECT_LT((tau - tau_fd).norm(), 1e-5 * (1 + tau.norm())) << "m=" << m << " t=" << t;
      // Inertial rate from R_dot R^T, rotated into the body frame.
      const Eigen::Vector3d w_I = vee((R(t + h) - R(t - h)) / (2 * h) * R(t).transpose());
      EXPECT_LT((path.wI(t) - w_I).norm(), 1e-8);
    }
  }
}

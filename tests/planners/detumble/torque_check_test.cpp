// The dense torque check: its Lipschitz bound really bounds the torque's slope, and its verdict
// agrees with a brute-force fine grid evaluated through BezierPath::torqueB.
#include "grapple/detumble/torque_check.hpp"

#include <gtest/gtest.h>

#include <random>

#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/paper_cases.hpp"

namespace gd = grapple::detumble;

namespace {
Eigen::Vector3d bruteMax(const gd::BezierPath& path, const Eigen::Matrix3d& I, int n) {
  Eigen::Vector3d mx = Eigen::Vector3d::Zero();
  for (int k = 0; k <= n; ++k)
    mx = mx.cwiseMax(path.torqueB(path.duration_s * k / n, I).cwiseAbs());
  return mx;
}
}  // namespace

TEST(TorqueCheck, LipschitzBoundExceedsEverySlope) {
  std::mt19937_64 rng(3);
  for (const char* name : {"20", "heavy"})
    for (int m : {4, 6, 9}) {
      gd::DetumbleProblem p = gd::paperCase(name);
      p.degree = m;
      const int n = gd::designSize(m);
      Eigen::VectorXd lo(n), hi(n), x(n);
      gd::designBox(p, lo, hi);
      for (int i = 0; i < n; ++i) x(i) = lo(i) + (hi(i) - lo(i)) * double(rng() >> 11) * 0x1.0p-53;
      const gd::BezierPath path = gd::makePath(p, x, 5.0);
      const double L = gd::torqueLipschitzBound(path, p.inertia_B_kgm2);
      const int N = 4000;
      const double h = path.duration_s / N;
      double max_slope = 0.0;
      Eigen::Vector3d prev = path.torqueB(0.0, p.inertia_B_kgm2);
      for (int k = 1; k <= N; ++k) {
        const Eigen::Vector3d cur = path.torqueB(k * h, p.inertia_B_kgm2);
        max_slope = std::max(max_slope, (cur - prev).norm() / h);
        prev = cur;
      }
      EXPECT_GT(max_slope, 0.0);
      EXPECT_LE(max_slope, L) << name << " m=" << m;
    }
}

TEST(TorqueCheck, CertifiesExactlyWhenTheFineGridAgrees) {
  gd::DetumbleProblem p = gd::paperCase("heavy");
  const gd::BezierPath path = gd::makePath(p, Eigen::Vector3d(-0.4, -0.8, 0.5), 12.0);
  const Eigen::Vector3d peak = bruteMax(path, p.inertia_B_kgm2, 200000);
  // Limit 1 % above the true peak on every axis: certified, bound between peak and limit.
  const Eigen::Vector3d loose = 1.01 * peak;
  const gd::TorqueCheck ok = gd::checkTorque(path, p.inertia_B_kgm2, loose, 64, 24);
  EXPECT_TRUE(ok.certified);
  EXPECT_TRUE((ok.upper_bound_Nm.array() >= peak.array() - 1e-12).all());
  EXPECT_TRUE((ok.upper_bound_Nm.array() <= loose.array()).all());
  EXPECT_TRUE((ok.max_sampled_Nm.array() <= peak.array() + 1e-12).all());
  // Limit just below the true peak on one axis: never certified.
  Eigen::Vector3d tight = loose;
  tight(2) = 0.999 * peak(2);
  EXPECT_FALSE(gd::checkTorque(path, p.inertia_B_kgm2, tight, 64, 24).certified);
}

TEST(TorqueCheck, ItsTorqueFormulaAgreesWithBezierPathTorqueB) {
  // The checker evaluates the body-frame rates from the Euler rates directly; BezierPath::torqueB
  // goes through R^T J_phi. Same grid (no bisection): same largest samples.
  for (const char* name : {"20", "heavy"}) {
    gd::DetumbleProblem p = gd::paperCase(name);
    const gd::BezierPath path = gd::makePath(p, Eigen::Vector3d(-0.4, -0.8, 0.5), 12.0);
    const gd::TorqueCheck c = gd::checkTorque(path, p.inertia_B_kgm2,
                                              Eigen::Vector3d::Constant(1e9), 500, 0);
    const Eigen::Vector3d ref = bruteMax(path, p.inertia_B_kgm2, 500);
    EXPECT_LT((c.max_sampled_Nm - ref).cwiseAbs().maxCoeff(), 1e-12 * ref.maxCoeff()) << name;
  }
}

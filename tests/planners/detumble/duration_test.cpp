// Shortest admissible duration: the quartic bound for a pure spin (derived below), the
// non-monotone torque-vs-T behaviour and how the ray start handles it, and agreement of the
// closed-form search with BezierPath::torqueB (computed through R^T J_phi, not the search's
// body-frame matrices).
#include <gtest/gtest.h>

#include <cmath>

#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/paper_cases.hpp"

namespace gd = grapple::detumble;

namespace {

double peakTorque(const gd::BezierPath& path, const Eigen::Matrix3d& I, int n = 6000) {
  double mx = 0.0;
  for (int k = 0; k <= n; ++k)
    mx = std::max(mx, path.torqueB(path.duration_s * k / n, I).cwiseAbs().maxCoeff());
  return mx;
}

// Quartic pure spin, alpha(s) = a0 + T w0 g(s) with control points 0, 1/4, g1, g1, g1 of g.
// With u = 1 - s and k = 12 g1 - 3: g'(s) = u^3 + k u^2 (1-u), g''(s) = -(3(1-k)u^2 + 2ku), and
// alpha_ddot = w0 g''/T, so T_min = I w0 max|g''| / tau. max|g''| = 3 - k for k <= 1.5 and
// k^2 / (3(k-1)) above; the minimum over k is 4/3 at k = 2 (g1 = 5/12): T_q = (4/3) I w0 / tau.
double maxAbsGddot(double k) {
  double mx = 0.0;
  for (int i = 0; i <= 100000; ++i) {
    const double u = i / 100000.0;
    mx = std::max(mx, std::abs(3 * (1 - k) * u * u + 2 * k * u));
  }
  return mx;
}

}  // namespace

TEST(QuarticBound, BruteForceOverTheFreePointGivesFourThirds) {
  double best = 1e9, best_k = 0;
  for (double k = 0.0; k <= 4.0; k += 1e-3) {
    const double v = maxAbsGddot(k);
    if (v < best) {
      best = v;
      best_k = k;
    }
  }
  EXPECT_NEAR(best, 4.0 / 3.0, 1e-5);
  EXPECT_NEAR(best_k, 2.0, 2e-3);
}

TEST(ShortestDuration, QuarticPureSpinMatchesTheClosedForm) {
  for (const char* name : {"20", "50"}) {
    gd::DetumbleProblem p = gd::paperCase(name);
    const double Iz = p.inertia_B_kgm2(2, 2), w0 = -p.phi_dot_start_rad_s.x(), tau = 0.6;
    const double T_q = 4.0 / 3.0 * Iz * w0 / tau;  // 2.0544 s for the 20 % case
    const Eigen::Vector3d phi_f(p.phi_start_rad.x() - T_q * w0 * 5.0 / 12.0, 0.0, 0.0);
    gd::PsoOptions o;
    o.constraint_samples = 48;  // the peak sits at s = 1/3, a sample
    o.constraint_margin = 0.0;  // the full limit
    o.duration_margin = 0.0;
    const gd::DurationSearch d = gd::shortestDuration(p, o, phi_f);
    ASSERT_TRUE(d.ok);
    EXPECT_NEAR(d.duration_s, T_q, 1e-9 * T_q) << name;
    EXPECT_EQ(d.fixed_point_iterations, 1);  // trig does not depend on T for a z spin
    // Effort against an independent quadrature: tau_z = Iz alpha_ddot only.
    const gd::BezierPath path = gd::makePath(p, phi_f, d.duration_s);
    double effort = 0.0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
      const double t = d.duration_s * (k + 0.5) / n;
      effort += std::pow(Iz * path.phiDdot(t).x(), 2) * d.duration_s / n;
    }
    EXPECT_NEAR(d.effort, effort, 1e-6 * effort);
  }
  EXPECT_NEAR(4.0 / 3.0 * 15.408 * 0.06 / 0.6, 2.05, 0.01);  // detumble.md §5 "about 2.05 s"
}

TEST(ShortestDuration, TorqueIsNotMonotoneInTAndTheRayStartIsReturned) {
  // Fixed alpha_f: from the closed form above, with D = (alpha_f - alpha_s) / w0 the peak torque
  // is (I w0 / D) x 0.75 at T = 4D and (I w0 / D) x 0.5625 at T = 8D/3.
  gd::DetumbleProblem p = gd::paperCase("20");
  const double Iz = p.inertia_B_kgm2(2, 2), w0 = 0.06, D = 2.0;
  const Eigen::Vector3d phi_f(p.phi_start_rad.x() - w0 * D, 0.0, 0.0);
  const double unit = Iz * w0 / D;
  const double at_4D = peakTorque(gd::makePath(p, phi_f, 4 * D), p.inertia_B_kgm2);
  const double at_8D3 = peakTorque(gd::makePath(p, phi_f, 8 * D / 3), p.inertia_B_kgm2);
  EXPECT_NEAR(at_4D, 0.75 * unit, 1e-3 * unit);
  EXPECT_NEAR(at_8D3, 0.5625 * unit, 1e-3 * unit);
  EXPECT_LT(at_8D3, at_4D);  // a shorter T with a smaller peak: not monotone

  // A limit between the two: an island of admissible T around 8D/3 below a band of
  // inadmissible T around 4D. The search returns the island's lower end, the global shortest.
  p.torque_limit_Nm = Eigen::Vector3d::Constant(0.65 * unit);
  gd::PsoOptions o;
  o.constraint_samples = 64;
  o.constraint_margin = 0.0;
  o.duration_margin = 0.0;
  const gd::DurationSearch d = gd::shortestDuration(p, o, phi_f);
  ASSERT_TRUE(d.ok);
  EXPECT_LT(d.duration_s, 8 * D / 3);
  EXPECT_GT(peakTorque(gd::makePath(p, phi_f, 4 * D), p.inertia_B_kgm2), 0.65 * unit);
  EXPECT_LE(peakTorque(gd::makePath(p, phi_f, d.duration_s * 1.001), p.inertia_B_kgm2),
            0.65 * unit);
  EXPECT_NEAR(peakTorque(gd::makePath(p, phi_f, d.duration_s), p.inertia_B_kgm2), 0.65 * unit,
              2e-3 * unit);
  for (double T = 0.1; T < 0.999 * d.duration_s; T *= 1.02)
    EXPECT_GT(peakTorque(gd::makePath(p, phi_f, T), p.inertia_B_kgm2, 2000), 0.65 * unit) << T;
}

TEST(ShortestDuration, ClosedFormSitsOnTheConstraintForTheHeavyCase) {
  // Twice: with the principal (diagonal) inertia of the case, which takes the
  // planner's shorter kernel, and with off-diagonal products of inertia, which
  // takes the general one.
  for (const bool full : {false, true}) {
    gd::DetumbleProblem p = gd::paperCase("heavy");
    if (full) p.inertia_B_kgm2 << 18.45, 1.2, -0.7, 1.2, 30.18, 2.1, -0.7, 2.1, 32.84;
    SCOPED_TRACE(full ? "full inertia" : "diagonal inertia");
    gd::PsoOptions o;
    o.constraint_margin = 0.0;
    o.duration_margin = 0.0;
    for (int m : {4, 7}) {
      p.degree = m;
      Eigen::VectorXd x = Eigen::VectorXd::Zero(gd::designSize(m));
      x.head<3>() = p.phi_start_rad + Eigen::Vector3d(-0.3, -0.1, 0.1);
      if (m > 4) x.tail(3).setConstant(0.02);
      const gd::DurationSearch d = gd::shortestDuration(p, o, x);
      ASSERT_TRUE(d.ok);
      EXPECT_GT(d.fixed_point_iterations,
                1);  // beta, gamma start rates: trig depends on T
      EXPECT_LT(d.fixed_point_iterations, 30);
      // On the constraint's samples (through BezierPath::torqueB): the limit is
      // reached at T ...
      const auto sampledPeak = [&](double T) {
        const gd::BezierPath path = gd::makePath(p, x, T);
        double mx = 0.0;
        const int n = gd::resolvedSamples(o, m);
        for (int k = 0; k <= n; ++k)
          mx = std::max(mx, path.torqueB(T * k / n, p.inertia_B_kgm2).cwiseAbs().maxCoeff());
        return mx;
      };
      EXPECT_NEAR(sampledPeak(d.duration_s), 0.6, 1e-9);
      // ... exceeded just below it and respected above it.
      EXPECT_GT(sampledPeak(d.duration_s * (1 - 1e-6)), 0.6);
      for (double f : {1.0001, 1.01, 1.1, 1.5, 3.0}) EXPECT_LE(sampledPeak(d.duration_s * f), 0.6);
    }
  }
}

TEST(ShortestDuration, MarginsMakeTheSearchConservative) {
  // With (1 - margin) x limit on the samples and a window [T, (1 + d) T], the
  // searched T is admissible for the full limit over the whole window.
  gd::DetumbleProblem p = gd::paperCase("heavy");
  const Eigen::Vector3d x = p.phi_start_rad + Eigen::Vector3d(-0.3, -0.1, 0.1);
  gd::PsoOptions o;
  const gd::DurationSearch d = gd::shortestDuration(p, o, x);
  ASSERT_TRUE(d.ok);
  for (double f = 1.0; f <= 1.0 + o.duration_margin; f += o.duration_margin / 10)
    EXPECT_LE(peakTorque(gd::makePath(p, x, d.duration_s * f), p.inertia_B_kgm2), 0.6);
  o.constraint_margin = 0.0;
  o.duration_margin = 0.0;
  EXPECT_LT(gd::shortestDuration(p, o, x).duration_s, d.duration_s);
}

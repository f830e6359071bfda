// The reduced model's closed forms (contact_law.hpp) against a fine RK4 integration of eq. 16.
#include "grapple/contact/impact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace grapple::contact {
namespace {

constexpr double kM = 1.555;                             // kg, Zhang's first Table 3 row
constexpr double kV0 = 0.2 + 0.15 * (2.0 * M_PI / 180.0);  // m/s
constexpr double kRestitutions[] = {0.3, 0.5, 0.9};

std::string label(DampingModel m, double c) {
  return std::string(dampingModelName(m)) + " c_r=" + std::to_string(c);
}

TEST(Impact, ExactPeakMatchesIntegrationForEveryModel) {
  for (DampingModel model : kAllDampingModels) {
    for (double c : kRestitutions) {
      const ContactLaw law{model, 1e9, 1.5, c};
      const ImpactResult sim = integrateImpact(law, kM, kV0);
      ASSERT_TRUE(sim.separated) << label(model, c);
      const PeakForce exact = peakForceExact(law, kM, kV0);
      // Brief: within 0.1 %; the integration is far better than that.
      EXPECT_NEAR(exact.force_n, sim.peak_force_n, 1e-3 * sim.peak_force_n) << label(model, c);
      EXPECT_NEAR(exact.force_n, sim.peak_force_n, 1e-7 * sim.peak_force_n) << label(model, c);
      EXPECT_GT(exact.d_dot_m_s, 0.0) << label(model, c);  // peak during compression
      EXPECT_LT(exact.d_dot_m_s, kV0) << label(model, c);
    }
  }
}

// The trace the report plots (trace_every_steps): same integration, every n-th step kept, from
// the touch (F = 0, d_dot = v0) to the separation (d = 0): its largest force is the exact peak to
// the sampling of the trace, and its ends are the impact's.
TEST(Impact, TraceRunsFromTouchToSeparationThroughThePeak) {
  const ContactLaw law{DampingModel::kHuntCrossley, 1e9, 1.5, 0.9};
  ImpactOptions opt;
  opt.trace_every_steps = 100;
  const ImpactResult sim = integrateImpact(law, kM, kV0, opt);
  const ImpactResult plain = integrateImpact(law, kM, kV0);
  ASSERT_TRUE(sim.separated);
  EXPECT_EQ(sim.peak_force_n, plain.peak_force_n);  // tracing changes nothing
  EXPECT_TRUE(plain.trace.empty());
  ASSERT_GT(sim.trace.size(), 20u);
  EXPECT_EQ(sim.trace.front().t_s, 0.0);
  EXPECT_EQ(sim.trace.front().rate_m_s, kV0);
  EXPECT_NEAR(sim.trace.back().t_s, sim.duration_s, 1e-15);
  EXPECT_NEAR(sim.trace.back().deformation_m, 0.0, 1e-12 * sim.max_deformation_m);
  double f_max = 0.0, t_prev = -1.0;
  for (const ImpactPoint& p : sim.trace) {
    EXPECT_GT(p.t_s, t_prev);
    t_prev = p.t_s;
    f_max = std::max(f_max, p.force_n);
  }
  const double exact = peakForceExact(law, kM, kV0).force_n;
  EXPECT_LE(f_max, exact * (1.0 + 1e-9));
  EXPECT_GT(f_max, exact * (1.0 - 1e-3));  // 100 steps of 20000 per time scale between samples
}

TEST(Impact, MaxDeformationClosedFormMatchesIntegration) {
  for (DampingModel model : kAllDampingModels) {
    for (double c : kRestitutions) {
      const ContactLaw law{model, 1e9, 1.5, c};
      const ImpactResult sim = integrateImpact(law, kM, kV0);
      const double dmax = maxDeformation(law, kM, kV0);
      EXPECT_NEAR(dmax, sim.max_deformation_m, 1e-7 * dmax) << label(model, c);
    }
  }
}

TEST(Impact, ImpulseEqualsMomentumChange) {
  for (DampingModel model : kAllDampingModels) {
    const ContactLaw law{model, 1e9, 1.5, 0.5};
    const ImpactResult sim = integrateImpact(law, kM, kV0);
    const double dp = kM * (kV0 - sim.exit_velocity_m_s);
    EXPECT_NEAR(sim.impulse_n_s, dp, 1e-6 * dp) << dampingModelName(model);
  }
}

TEST(Impact, ElasticLimitReturnsTheApproachSpeed) {
  for (DampingModel model : kAllDampingModels) {
    const ContactLaw law{model, 1e9, 1.5, 1.0 - 1e-6};
    const ImpactResult sim = integrateImpact(law, kM, kV0);
    ASSERT_TRUE(sim.separated);
    EXPECT_NEAR(-sim.exit_velocity_m_s, kV0, 1e-5 * kV0) << dampingModelName(model);
    // Hertz contact duration 2 d_max / v0 * int_0^1 (1 - s^(a+1))^(-1/2) ds
    //   = 2 d_max / v0 * B(1/(a+1), 1/2) / (a+1)  (= 2.9432 d_max / v0 at a = 1.5).
    const double n = 2.5;
    const double beta = std::tgamma(1.0 / n) * std::tgamma(0.5) / std::tgamma(1.0 / n + 0.5);
    const double t_hertz = 2.0 * beta / n * maxDeformation(law, kM, kV0) / kV0;
    EXPECT_NEAR(sim.duration_s, t_hertz, 1e-3 * t_hertz) << dampingModelName(model);
  }
}

TEST(Impact, PeakForceScalesWithIemToThePowerAOverAPlusOne) {
  // eq. 24-27: F_max = zeta M_ie^(a/(a+1)), checked on the integration, not the closed form.
  const ContactLaw law{DampingModel::kHerbertMcWhannell, 1e9, 1.5, 0.9};
  const double f1 = integrateImpact(law, kM, kV0).peak_force_n;
  const double f4 = integrateImpact(law, 4.0 * kM, kV0).peak_force_n;
  EXPECT_NEAR(f4 / f1, std::pow(4.0, 0.6), 1e-7);
}

// Small-damping theory: the energy lost in a Hertz impact is (4/3) f(c_r) of the kinetic
// energy (integrate lambda d^a d_dot^2 along the elastic path), so 1 - c_eff ~ (2/3) f(c_r).
// Models with f'(1) = -3/2 (Hunt-Crossley, Herbert-McWhannell, Lankarani-Nikravesh,
// Zhiying-Qishao, Hu-Guo) therefore reproduce c_r near 1; Lee-Wang (f'(1) = -3/4), Flores
// (-8/5) and Gonthier (-2) do not, even there.
TEST(Impact, EffectiveRestitutionNearOneFollowsFirstOrderTheory) {
  const double c = 0.99;
  for (DampingModel model : kAllDampingModels) {
    const ContactLaw law{model, 1e9, 1.5, c};
    const ImpactResult sim = integrateImpact(law, kM, kV0);
    const double predicted_loss = 2.0 / 3.0 * dampingFactor(model, c);
    EXPECT_NEAR(1.0 - sim.restitution, predicted_loss, 0.03 * predicted_loss)
        << dampingModelName(model);
  }
}

// The effective restitution of each model over c_r, printed for the report. Asserted only
// what every model satisfies: 0 < c_eff < 1 and c_eff increasing in c_r.
TEST(Impact, EffectiveRestitutionTable) {
  const double cs[] = {0.1, 0.3, 0.5, 0.7, 0.9, 0.99};
  std::printf("%-20s", "model \\ c_r");
  for (double c : cs) std::printf(" %7.2f", c);
  std::printf("\n");
  for (DampingModel model : kAllDampingModels) {
    std::printf("%-20s", std::string(dampingModelName(model)).c_str());
    double prev = 0.0;
    for (double c : cs) {
      const ImpactResult sim = integrateImpact({model, 1e9, 1.5, c}, kM, kV0);
      std::printf(" %7.4f", sim.restitution);
      EXPECT_GT(sim.restitution, prev) << label(model, c);
      EXPECT_LT(sim.restitution, 1.0) << label(model, c);
      prev = sim.restitution;
    }
    std::printf("\n");
  }
}

// capture.md §3: the closed form F'_max = K d_max^a is "1 % low at c_r = 0.9, 18 % low for
// Herbert-McWhannell at c_r = 0.5 and about 50 % low for Flores/Gonthier/Hu-Guo at 0.3".
double closedFormDeficit(DampingModel model, double c) {
  const ContactLaw law{model, 1e9, 1.5, c};
  const double closed = peakForceClosedForm(law, kM, kV0);
  const double integrated = integrateImpact(law, kM, kV0).peak_force_n;
  return 1.0 - closed / integrated;
}

TEST(Impact, SpecStatementsOnTheClosedFormDeficit) {
  // "1 % low at 0.9" (Herbert-McWhannell, the paper's model): accept 0.5 % to 1.5 %.
  const double d09 = closedFormDeficit(DampingModel::kHerbertMcWhannell, 0.9);
  EXPECT_GT(d09, 0.005);
  EXPECT_LT(d09, 0.015);
  // "18 % low for Herbert-McWhannell at 0.5": accept 16 % to 20 %.
  const double d05 = closedFormDeficit(DampingModel::kHerbertMcWhannell, 0.5);
  EXPECT_GT(d05, 0.16);
  EXPECT_LT(d05, 0.20);
  // "about 50 % low for Flores/Gonthier/Hu-Guo at 0.3": accept 40 % to 60 %.
  for (DampingModel m : {DampingModel::kFlores, DampingModel::kGonthier, DampingModel::kHuGuo}) {
    const double d03 = closedFormDeficit(m, 0.3);
    EXPECT_GT(d03, 0.40) << dampingModelName(m);
    EXPECT_LT(d03, 0.60) << dampingModelName(m);
  }
  std::printf("closed-form deficit: HM 0.9 %.4f, HM 0.5 %.4f\n", d09, d05);
}

TEST(Impact, ZhangTable3FirstRowNumericalColumn) {
  // capture.md §5: M_ie = 1.555 kg gives 0.844 kN by the paper's full-system integration.
  // The reduced model is that integration's one-body limit: accept 1 %.
  const ContactLaw law{DampingModel::kHerbertMcWhannell, 1e9, 1.5, 0.9};
  EXPECT_NEAR(integrateImpact(law, kM, kV0).peak_force_n, 844.0, 0.01 * 844.0);
}

}  // namespace
}  // namespace grapple::contact

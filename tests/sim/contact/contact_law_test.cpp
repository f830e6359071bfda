// Closed forms of the contact law (capture.md §3) against theory that does not use them.
#include "grapple/contact/contact_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace grapple::contact {
namespace {

TEST(DampingModel, NamesRoundTrip) {
  for (DampingModel m : kAllDampingModels) {
    EXPECT_EQ(dampingModelFromName(dampingModelName(m)), m);
  }
}

TEST(DampingModel, UnknownNameListsValidOnes) {
  try {
    dampingModelFromName("hunt_crossley");
    FAIL() << "no exception";
  } catch (const ContactError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'hunt_crossley'"), std::string::npos) << msg;
    for (DampingModel m : kAllDampingModels) {
      EXPECT_NE(msg.find(std::string(dampingModelName(m))), std::string::npos) << msg;
    }
  }
}

TEST(DampingModel, ElasticAtFullRestitutionAndRangeChecked) {
  for (DampingModel m : kAllDampingModels) {
    EXPECT_EQ(dampingFactor(m, 1.0), 0.0) << dampingModelName(m);
    EXPECT_GT(dampingFactor(m, 0.5), 0.0) << dampingModelName(m);
    EXPECT_THROW(dampingFactor(m, 0.0), ContactError);
    EXPECT_THROW(dampingFactor(m, 1.0 + 1e-12), ContactError);
    EXPECT_THROW(dampingFactor(m, std::nan("")), ContactError);
  }
}

TEST(DampingModel, TableValuesAtHalf) {
  // capture.md §3 table evaluated by hand at c = 0.5.
  const double c = 0.5;
  EXPECT_DOUBLE_EQ(dampingFactor(DampingModel::kHuntCrossley, c), 0.75);
  EXPECT_DOUBLE_EQ(dampingFactor(DampingModel::kHerbertMcWhannell, c), 1.0);
  EXPECT_DOUBLE_EQ(dampingFactor(DampingModel::kLankaraniNikravesh, c), 0.5625);
  EXPECT_DOUBLE_EQ(dampingFactor(DampingModel::kLeeWang, c), 0.375);
  EXPECT_DOUBLE_EQ(dampingFactor(DampingModel::kFlores, c), 1.6);
  EXPECT_DOUBLE_EQ(dampingFactor(DampingModel::kGonthier, c), 1.5);
  EXPECT_DOUBLE_EQ(dampingFactor(DampingModel::kZhiyingQishao, c), 0.5625 * std::exp(1.0));
  EXPECT_DOUBLE_EQ(dampingFactor(DampingModel::kHuGuo, c), 1.5);
}

TEST(ContactForce, ZeroOutsideContactAndNeverPulls) {
  const ContactLaw law{DampingModel::kFlores, 1e9, 1.5, 0.3};
  const double v0 = 0.2;
  const double lambda = hysteresisDamping(law, v0);
  EXPECT_EQ(contactForce(law, lambda, 0.0, 1.0), 0.0);
  EXPECT_EQ(contactForce(law, lambda, -1e-4, 1.0), 0.0);
  const double d = 1e-4;
  EXPECT_DOUBLE_EQ(contactForce(law, lambda, d, 0.0), 1e9 * std::pow(d, 1.5));
  // The law changes sign at d_dot = -K / lambda = -v0 / f; beyond it the force is clamped.
  const double v_zero = -law.stiffness / lambda;
  EXPECT_GT(contactForce(law, lambda, d, 0.99 * v_zero), 0.0);
  EXPECT_EQ(contactForce(law, lambda, d, 1.01 * v_zero), 0.0);
}

TEST(ClosedForm, ElasticLimitIsHertzEnergyBalance) {
  // c_r = 1: all kinetic energy is stored, M v0^2 / 2 = K d_max^(a+1) / (a+1).
  const double m = 3.0, v0 = 0.25;
  for (DampingModel model : kAllDampingModels) {
    const ContactLaw law{model, 2e8, 1.5, 1.0};
    const double hertz = std::pow(2.5 * m * v0 * v0 / (2.0 * 2e8), 1.0 / 2.5);
    EXPECT_NEAR(maxDeformation(law, m, v0), hertz, 1e-14 * hertz);
    // Near-elastic: the cancellation-free form stays continuous (no 0/0 blow-up).
    const ContactLaw near{model, 2e8, 1.5, 1.0 - 1e-9};
    EXPECT_NEAR(maxDeformation(near, m, v0), hertz, 1e-8 * hertz);
    // Elastic peak is at maximum deformation, so both peak forces agree.
    const double fc = peakForceClosedForm(law, m, v0);
    EXPECT_NEAR(peakForceExact(law, m, v0).force_n, fc, 1e-12 * fc);
  }
}

TEST(ClosedForm, DeformationCurveEndsAtZeroAndIsMonotone) {
  const ContactLaw law{DampingModel::kGonthier, 1e9, 1.5, 0.3};
  const double m = 2.0, v0 = 0.2;
  EXPECT_EQ(deformationAtRate(law, m, v0, v0), 0.0);
  double prev = maxDeformation(law, m, v0);
  for (int i = 1; i <= 100; ++i) {
    const double d = deformationAtRate(law, m, v0, v0 * i / 100.0);
    EXPECT_LT(d, prev);
    prev = d;
  }
  EXPECT_THROW(deformationAtRate(law, m, v0, 1.01 * v0), ContactError);
  EXPECT_THROW(deformationAtRate(law, -1.0, v0, 0.0), ContactError);
}

TEST(ClosedForm, ZhangTable3FirstRowClosedFormColumn) {
  // capture.md §5: M_ie = 1.555 kg, Herbert-McWhannell K = 1e9, a = 1.5, c_r = 0.9,
  // v0 = 0.2 + 0.15 w_tz with w_tz = 2 deg/s; paper's closed-form F'_max = 0.834 kN.
  // Tolerance 0.3 %: M_ie is printed with 4 digits and F with 3.
  const ContactLaw law{DampingModel::kHerbertMcWhannell, 1e9, 1.5, 0.9};
  const double v0 = 0.2 + 0.15 * (2.0 * M_PI / 180.0);
  EXPECT_NEAR(peakForceClosedForm(law, 1.555, v0), 834.0, 0.003 * 834.0);
}

}  // namespace
}  // namespace grapple::contact

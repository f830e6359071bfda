#include "grapple/contact/contact_law.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace grapple::contact {
namespace {

struct NamedModel {
  DampingModel model;
  std::string_view name;
};

constexpr std::array<NamedModel, 8> kNames = {{
    {DampingModel::kHuntCrossley, "hunt-crossley"},
    {DampingModel::kHerbertMcWhannell, "herbert-mcwhannell"},
    {DampingModel::kLankaraniNikravesh, "lankarani-nikravesh"},
    {DampingModel::kLeeWang, "lee-wang"},
    {DampingModel::kFlores, "flores"},
    {DampingModel::kGonthier, "gonthier"},
    {DampingModel::kZhiyingQishao, "zhiying-qishao"},
    {DampingModel::kHuGuo, "hu-guo"},
}};

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void requirePositive(double v, const char* what) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw ContactError(std::string("contact: ") + what + " must be finite and > 0, got " + num(v));
  }
}

void requireRestitution(double c_r) {
  if (!(std::isfinite(c_r) && c_r > 0.0 && c_r <= 1.0)) {
    throw ContactError("contact: restitution c_r must be in (0, 1], got " + num(c_r));
  }
}

// y - log(1 + y) for y >= 0 without cancellation: the alternating series for small y.
double yMinusLog1p(double y) {
  if (y >= 0.1) return y - std::log1p(y);
  // sum_{k>=2} (-1)^k y^k / k; at y < 0.1 the terms shrink by 10x, 16 terms reach 1e-17.
  double term = y * y;  // y^k
  double sum = 0.0;
  for (int k = 2; k < 40; ++k) {
    const double add = ((k % 2 == 0) ? term : -term) / k;
    sum += add;
    if (std::abs(add) <= 1e-18 * sum) break;
    term *= y;
  }
  return sum;
}

// h(x) = [f (1 - x) - ln((1 + f) / (1 + f x))] / f^2, x = d_dot / v0 in [0, 1]: eq. 19 in
// dimensionless form, d^(a+1) = M (a+1) v0^2 / K * h(x). With y = f(1-x)/(1+fx) the bracket is
// (y - log1p(y)) + y f x, a sum of non-negative terms; h -> (1 - x^2)/2 as f -> 0 (Hertz).
double hDimensionless(double f, double x) {
  if (f == 0.0) return 0.5 * (1.0 - x) * (1.0 + x);
  const double y = f * (1.0 - x) / (1.0 + f * x);
  return (yMinusLog1p(y) + y * f * x) / (f * f);
}

// Force scale K (M (a+1) v0^2 / K)^(a/(a+1)) [N]: F = scale * h^p (1 + f x).
double forceScale(const ContactLaw& law, double m_ie_kg, double v0_m_s) {
  const double a = law.exponent;
  const double p = a / (a + 1.0);
  return law.stiffness * std::pow(m_ie_kg * (a + 1.0) * v0_m_s * v0_m_s / law.stiffness, p);
}

void validateImpact(const ContactLaw& law, double m_ie_kg, double v0_m_s) {
  validate(law);
  requirePositive(m_ie_kg, "effective mass M_ie [kg]");
  requirePositive(v0_m_s, "approach velocity v0 [m/s]");
}

}  // namespace

std::string_view dampingModelName(DampingModel model) {
  for (const NamedModel& n : kNames) {
    if (n.model == model) return n.name;
  }
  return "unknown";
}

std::string dampingModelNames() {
  std::string out;
  for (const NamedModel& n : kNames) {
    if (!out.empty()) out += ", ";
    out += n.name;
  }
  return out;
}

DampingModel dampingModelFromName(std::string_view name) {
  for (const NamedModel& n : kNames) {
    if (n.name == name) return n.model;
  }
  throw ContactError("contact: unknown damping model '" + std::string(name) +
                     "'; valid models: " + dampingModelNames());
}

double dampingFactor(DampingModel model, double c) {
  requireRestitution(c);
  switch (model) {
    case DampingModel::kHuntCrossley: return 3.0 * (1.0 - c) / 2.0;
    case DampingModel::kHerbertMcWhannell:
      return 6.0 * (1.0 - c) / ((2.0 * c - 1.0) * (2.0 * c - 1.0) + 3.0);
    case DampingModel::kLankaraniNikravesh: return 3.0 * (1.0 - c * c) / 4.0;
    case DampingModel::kLeeWang: return 3.0 * (1.0 - c) / 4.0;
    case DampingModel::kFlores: return 8.0 * (1.0 - c) / (5.0 * c);
    case DampingModel::kGonthier: return (1.0 - c * c) / c;
    case DampingModel::kZhiyingQishao: return 3.0 * (1.0 - c * c) * std::exp(2.0 * (1.0 - c)) / 4.0;
    case DampingModel::kHuGuo: return 3.0 * (1.0 - c) / (2.0 * c);
  }
  throw ContactError("contact: invalid DampingModel value");
}

void validate(const ContactLaw& law) {
  requirePositive(law.stiffness, "stiffness K [N/m^a]");
  requirePositive(law.exponent, "exponent a");
  requireRestitution(law.restitution);
}

double hysteresisDamping(const ContactLaw& law, double v0_m_s) {
  validate(law);
  requirePositive(v0_m_s, "approach velocity v0 [m/s]");
  return dampingFactor(law.model, law.restitution) * law.stiffness / v0_m_s;  // eq. 22
}

double contactForce(const ContactLaw& law, double lambda, double d_m, double d_dot_m_s) {
  if (!(d_m > 0.0)) return 0.0;
  const double da = std::pow(d_m, law.exponent);
  const double f = law.stiffness * da + lambda * da * d_dot_m_s;  // eq. 15
  return std::max(f, 0.0);  // a contact pushes, never pulls (see header)
}

double deformationAtRate(const ContactLaw& law, double m_ie_kg, double v0_m_s, double d_dot_m_s) {
  validateImpact(law, m_ie_kg, v0_m_s);
  if (!(d_dot_m_s >= 0.0 && d_dot_m_s <= v0_m_s)) {
    throw ContactError("contact: d_dot must be in [0, v0] = [0, " + num(v0_m_s) + "], got " +
                       num(d_dot_m_s));
  }
  const double a = law.exponent;
  const double f = dampingFactor(law.model, law.restitution);
  const double h = hDimensionless(f, d_dot_m_s / v0_m_s);
  // eq. 19 rearranged: d^(a+1) = M (a+1) v0^2 / K * h
  return std::pow(m_ie_kg * (a + 1.0) * v0_m_s * v0_m_s / law.stiffness * h, 1.0 / (a + 1.0));
}

double maxDeformation(const ContactLaw& law, double m_ie_kg, double v0_m_s) {
  return deformationAtRate(law, m_ie_kg, v0_m_s, 0.0);  // eq. 20
}

double peakForceClosedForm(const ContactLaw& law, double m_ie_kg, double v0_m_s) {
  return law.stiffness * std::pow(maxDeformation(law, m_ie_kg, v0_m_s), law.exponent);  // eq. 23
}

PeakForce peakForceExact(const ContactLaw& law, double m_ie_kg, double v0_m_s) {
  validateImpact(law, m_ie_kg, v0_m_s);
  const double a = law.exponent;
  const double p = a / (a + 1.0);
  const double f = dampingFactor(law.model, law.restitution);
  // phi(x) = h(x)^p (1 + f x): no logarithm, so h -> 0 at x = 1 is harmless (phi(1) = 0).
  auto phi = [&](double x) { return std::pow(hDimensionless(f, x), p) * (1.0 + f * x); };

  double x_best = 0.0;
  if (f > 0.0) {
    // Golden section on [0, 1] (maximization); phi is unimodal there (see header).
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double lo = 0.0, hi = 1.0;
    double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
    double f1 = phi(x1), f2 = phi(x2);
    while (hi - lo > 4.0 * std::numeric_limits<double>::epsilon()) {
      if (f1 < f2) {
        lo = x1; x1 = x2; f1 = f2;
        x2 = lo + r * (hi - lo); f2 = phi(x2);
      } else {
        hi = x2; x2 = x1; f2 = f1;
        x1 = hi - r * (hi - lo); f1 = phi(x1);
      }
      if (!(x1 < x2)) break;  // the bracket is down to rounding
    }
    x_best = (f1 >= f2) ? x1 : x2;
    if (phi(0.0) > phi(x_best)) x_best = 0.0;  // cannot happen for f > 0 (phi'(0) = f h(0)^p > 0)
  }
  PeakForce out;
  out.force_n = forceScale(law, m_ie_kg, v0_m_s) * phi(x_best);
  out.d_dot_m_s = x_best * v0_m_s;
  out.deformation_m = deformationAtRate(law, m_ie_kg, v0_m_s, out.d_dot_m_s);
  return out;
}

}  // namespace grapple::contact

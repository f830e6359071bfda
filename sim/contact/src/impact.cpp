#include "grapple/contact/impact.hpp"

#include <algorithm>
#include <cmath>

namespace grapple::contact {
namespace {

struct State {
  double d = 0.0;  // penetration [m]
  double v = 0.0;  // its rate [m/s]
};

struct Rhs {
  const ContactLaw& law;
  double lambda;
  double inv_m;
  State operator()(const State& s) const {
    return {s.v, -contactForce(law, lambda, s.d, s.v) * inv_m};  // eq. 16
  }
};

State rk4(const Rhs& rhs, const State& s, double h) {
  const State k1 = rhs(s);
  const State k2 = rhs({s.d + 0.5 * h * k1.d, s.v + 0.5 * h * k1.v});
  const State k3 = rhs({s.d + 0.5 * h * k2.d, s.v + 0.5 * h * k2.v});
  const State k4 = rhs({s.d + h * k3.d, s.v + h * k3.v});
  return {s.d + h / 6.0 * (k1.d + 2.0 * k2.d + 2.0 * k3.d + k4.d),
          s.v + h / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v)};
}

// Vertex of the parabola through (-h, y0), (0, y1), (h, y2): the refined maximum value and
// its time offset from the middle sample.
void parabolicPeak(double y0, double y1, double y2, double h, double* y_peak, double* t_off) {
  const double den = y0 - 2.0 * y1 + y2;
  if (den >= 0.0) {  // not a strict maximum: keep the sample
    *y_peak = y1;
    *t_off = 0.0;
    return;
  }
  const double s = 0.5 * (y0 - y2) / den;  // in units of h, |s| <= 1/2 at a sampled max
  *y_peak = y1 - 0.25 * (y0 - y2) * s;
  *t_off = s * h;
}

}  // namespace

ImpactResult integrateImpact(const ContactLaw& law, double m_ie_kg, double v0_m_s,
                             const ImpactOptions& options) {
  const double lambda = hysteresisDamping(law, v0_m_s);  // validates law and v0
  const double d_scale = maxDeformation(law, m_ie_kg, v0_m_s);  // validates M_ie
  if (options.steps_per_time_scale < 10 || !(options.max_time_scales > 0.0)) {
    throw ContactError("contact: ImpactOptions need steps_per_time_scale >= 10 and max_time_scales > 0");
  }
  const double t_scale = d_scale / v0_m_s;
  const double h = t_scale / options.steps_per_time_scale;
  const long max_steps = static_cast<long>(options.max_time_scales * options.steps_per_time_scale);
  const Rhs rhs{law, lambda, 1.0 / m_ie_kg};

  ImpactResult out;
  State s{0.0, v0_m_s};
  // Three-sample windows of force and deformation for parabolic refinement of the maxima.
  double f_prev = 0.0, f_cur = 0.0;
  double d_prev = 0.0, d_cur = 0.0;
  double impulse = 0.0;
  const int every = options.trace_every_steps;
  if (every > 0) out.trace.push_back({0.0, 0.0, v0_m_s, 0.0});
  long k = 0;
  for (; k < max_steps; ++k) {
    const State next = rk4(rhs, s, h);
    if (next.d <= 0.0) {
      // Separation inside this step: Newton on the sub-step length tau with d(tau) = 0.
      double tau = (s.v < 0.0) ? std::min(h, -s.d / s.v) : h;
      State at = rk4(rhs, s, tau);
      for (int it = 0; it < 20 && at.v < 0.0; ++it) {
        const double step = at.d / at.v;
        tau = std::clamp(tau - step, 0.0, h);
        at = rk4(rhs, s, tau);
        if (std::abs(step) <= 1e-15 * h) break;
      }
      impulse += 0.5 * tau * (f_cur + contactForce(law, lambda, at.d, at.v));
      out.separated = true;
      out.duration_s = k * h + tau;
      out.exit_velocity_m_s = at.v;
      if (every > 0) out.trace.push_back({out.duration_s, at.d, at.v, contactForce(law, lambda, at.d, at.v)});
      s = at;
      ++k;
      break;
    }
    const double f_next = contactForce(law, lambda, next.d, next.v);
    if (every > 0 && (k + 1) % every == 0) out.trace.push_back({(k + 1) * h, next.d, next.v, f_next});
    impulse += 0.5 * h * (f_cur + f_next);
    if (k >= 1 && f_cur >= f_prev && f_cur > f_next && f_cur > out.peak_force_n) {
      double peak = 0.0, off = 0.0;
      parabolicPeak(f_prev, f_cur, f_next, h, &peak, &off);
      out.peak_force_n = peak;
      out.time_of_peak_s = k * h + off;
    }
    if (k >= 1 && d_cur >= d_prev && d_cur > next.d && d_cur > out.max_deformation_m) {
      double peak = 0.0, off = 0.0;
      parabolicPeak(d_prev, d_cur, next.d, h, &peak, &off);
      out.max_deformation_m = peak;
    }
    f_prev = f_cur;
    f_cur = f_next;
    d_prev = d_cur;
    d_cur = next.d;
    s = next;
  }
  out.steps = k;
  out.impulse_n_s = impulse;
  if (!out.separated) out.duration_s = k * h;
  out.restitution = -out.exit_velocity_m_s / v0_m_s;
  return out;
}

}  // namespace grapple::contact

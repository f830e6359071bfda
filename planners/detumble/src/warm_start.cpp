// The decoupled time-optimal Bezier path (warm start of the PSO, detumble.hpp).
#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>

#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/euler.hpp"

namespace grapple::detumble {
namespace {

// Minimax of g = G (u_fixed + E z) over z by Lawson's iteratively reweighted least squares on a
// uniform grid of s (the weights concentrate on the extremal points and the weighted
// least-squares solution converges to the Chebyshev one).
DecoupledShape computeShape(int m) {
  DecoupledShape out;
  out.degree = m;
  out.u.assign(static_cast<std::size_t>(m + 1), 0.0);
  if (m == 4) {
    // Closed form (detumble.hpp): kappa = 5/3, peak 12 * 4/9.
    out.u = {0.0, 1.0, 5.0 / 3.0, 5.0 / 3.0, 5.0 / 3.0};
    out.peak = 12.0 * 4.0 / 9.0;
    return out;
  }
  constexpr int kGrid = 400;
  const int n = m - 3;  // unknowns: u_2..u_(m-3) and kappa = u_(m-2) = u_(m-1) = u_m
  // G: g(s_k) = m (m-1) sum_j Delta^2 u_j B_j^(m-2)(s_k) as a row acting on u (m + 1 entries).
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(kGrid + 1, m + 1);
  double b[kMaxDegree + 1];
  for (int k = 0; k <= kGrid; ++k) {
    bernsteinBasis(m - 2, double(k) / kGrid, b);
    for (int j = 0; j <= m - 2; ++j) {
      const double c = m * (m - 1) * b[j];
      G(k, j) += c;
      G(k, j + 1) -= 2.0 * c;
      G(k, j + 2) += c;
    }
  }
  Eigen::VectorXd u_fixed = Eigen::VectorXd::Zero(m + 1);
  u_fixed(1) = 1.0;
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(m + 1, n);
  for (int j = 2; j <= m - 3; ++j) E(j, j - 2) = 1.0;
  for (int j = m - 2; j <= m; ++j) E(j, n - 1) = 1.0;
  const Eigen::MatrixXd A = G * E;
  const Eigen::VectorXd c = G * u_fixed;  // g = A z + c
  Eigen::VectorXd w = Eigen::VectorXd::Constant(kGrid + 1, 1.0 / (kGrid + 1));
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n), best_z = z;
  double best_peak = std::numeric_limits<double>::infinity();
  for (int it = 0; it < 500; ++it) {
    const Eigen::MatrixXd Aw = w.cwiseSqrt().asDiagonal() * A;
    const Eigen::VectorXd cw = w.cwiseSqrt().cwiseProduct(c);
    z = (Aw.transpose() * Aw).ldlt().solve(-(Aw.transpose() * cw));
    const Eigen::VectorXd r = (A * z + c).cwiseAbs();
    const double peak = r.maxCoeff();
    if (peak < best_peak) {
      best_peak = peak;
      best_z = z;
    }
    w = w.cwiseProduct(r);
    const double sum = w.sum();
    if (!(sum > 0.0)) break;
    w /= sum;
  }
  const Eigen::VectorXd u = u_fixed + E * best_z;
  for (int j = 0; j <= m; ++j) out.u[static_cast<std::size_t>(j)] = u(j);
  out.peak = best_peak;
  return out;
}

const DecoupledShape& decoupledShapeImpl(int degree) {
  if (!(degree >= kMinDegree && degree <= kMaxDegree))
    throw DetumbleError("decoupledShape: degree = " + std::to_string(degree) + " outside [4, 16]");
  static std::array<DecoupledShape, kMaxDegree + 1> shapes;
  static std::array<std::once_flag, kMaxDegree + 1> once;
  std::call_once(once[static_cast<std::size_t>(degree)],
                 [degree] { shapes[static_cast<std::size_t>(degree)] = computeShape(degree); });
  return shapes[static_cast<std::size_t>(degree)];
}

}  // namespace

const DecoupledShape& decoupledShape(int degree) { return decoupledShapeImpl(degree); }

namespace {

// Start body momentum h_B = I w_B.
Eigen::Vector3d startBodyMomentum(const DetumbleProblem& p) {
  return p.inertia_B_kgm2 * bodyRateFromEulerRates(p.phi_start_rad, p.phi_dot_start_rad_s);
}

}  // namespace

WarmStart decoupledWarmStart(const DetumbleProblem& p) {
  const int m = p.degree;
  const DecoupledShape& shape = decoupledShape(m);
  const Eigen::Vector3d& r = p.phi_dot_start_rad_s;
  const Eigen::Vector3d h_B = startBodyMomentum(p);
  WarmStart out;
  out.bang_bang_s = h_B.cwiseAbs().cwiseQuotient(p.torque_limit_Nm).maxCoeff();
  out.duration_s = out.bang_bang_s * shape.peak / m;
  const double T = out.duration_s;
  // P_j = phi_s + u_j (T/m) phi_dot_s per angle; the design holds phi_f = P_m and the inner
  // points as offsets from the degree-elevated quartic through phi_f at the same T (makePath).
  const Eigen::Vector3d d = (T / m) * r;
  const auto P = [&](int j) -> Eigen::Vector3d {
    return p.phi_start_rad + shape.u[static_cast<std::size_t>(j)] * d;
  };
  out.design = Eigen::VectorXd::Zero(designSize(m));
  const Eigen::Vector3d phi_f = P(m);
  out.design.head<3>() = phi_f;
  for (int j = 2; j <= m - 3; ++j) {
    // Elevated quartic 4 -> m: Q_j = sum_i C(4,i) C(m-4, j-i) / C(m, j) Q4_i with
    // Q4 = (phi_s, phi_s + (T/4) phi_dot_s, phi_f, phi_f, phi_f).
    Eigen::Vector3d Q = Eigen::Vector3d::Zero();
    for (int i = 0; i <= 4; ++i) {
      const double e = binomial(4, i) * binomial(m - 4, j - i) / binomial(m, j);
      const Eigen::Vector3d Q4 = i == 0   ? p.phi_start_rad
                                 : i == 1 ? Eigen::Vector3d(p.phi_start_rad + (T / 4.0) * r)
                                          : phi_f;
      Q += e * Q4;
    }
    out.design.segment<3>(3 * (j - 1)) = P(j) - Q;
  }
  return out;
}


WarmStart decoupledQuarticTradeoff(const DetumbleProblem& p) {
  // Quartic, one kappa for every angle (u = kappa d, d = (T/4) phi_dot_s): the torque is about
  // tau_i = 3 h_i g(s) / T with g = (1-s) ((k-2) + (4-3k) s), so int tau^T tau dt =
  // 9 |h|^2 int g^2 ds / T and T >= 3 T_bb max|g|. int_0^1 g^2 ds = a^2/3 + ab/6 + b^2/30 with
  // a = k - 2, b = 4 - 3k. For each kappa the best T is max(T_min, sqrt(w2 C / w1)); kappa by a
  // grid on [1, 3] refined by golden section.
  const Eigen::Vector3d h_B = startBodyMomentum(p);
  const double T_bb = h_B.cwiseAbs().cwiseQuotient(p.torque_limit_Nm).maxCoeff();
  const double h2 = h_B.squaredNorm();
  const double w1 = p.weight_time, w2 = p.weight_effort;
  const auto peak = [](double k) {
    const double a = k - 2.0, b = 4.0 - 3.0 * k;
    double mx = std::max(std::abs(a), 0.0);  // s = 0 (g(1) = 0)
    if (b != 0.0) {
      const double s = (b - a) / (2.0 * b);
      if (s > 0.0 && s < 1.0) mx = std::max(mx, std::abs((1.0 - s) * (a + b * s)));
    }
    return mx;
  };
  const auto durationAndCost = [&](double k, double& T) {
    const double a = k - 2.0, b = 4.0 - 3.0 * k;
    const double C = 9.0 * h2 * (a * a / 3.0 + a * b / 6.0 + b * b / 30.0);
    const double T_min = 3.0 * T_bb * peak(k);
    T = T_min;
    if (w1 > 0.0 && w2 > 0.0) T = std::max(T_min, std::sqrt(w2 * C / w1));
    return w1 * T + w2 * C / T;
  };
  double best_k = 5.0 / 3.0, T = 0.0, best = durationAndCost(best_k, T);
  for (int i = 0; i <= 400; ++i) {
    const double k = 1.0 + 2.0 * i / 400.0;
    const double c = durationAndCost(k, T);
    if (c < best) best = c, best_k = k;
  }
  double lo = best_k - 0.005, hi = best_k + 0.005;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 40; ++i) {
    const double k1 = hi - g * (hi - lo), k2 = lo + g * (hi - lo);
    double T1, T2;
    if (durationAndCost(k1, T1) < durationAndCost(k2, T2))
      hi = k2;
    else
      lo = k1;
  }
  WarmStart out;
  out.bang_bang_s = T_bb;
  durationAndCost(0.5 * (lo + hi), out.duration_s);
  out.design = Eigen::VectorXd::Zero(designSize(p.degree));
  out.design.head<3>() =
      p.phi_start_rad + 0.5 * (lo + hi) * (out.duration_s / 4.0) * p.phi_dot_start_rad_s;
  return out;
}

}  // namespace grapple::detumble

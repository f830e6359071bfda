// detail::Evaluator (evaluator.hpp): a design's Bezier path, its sampled torque constraints and
// effort as functions of the duration T, and the search for the shortest admissible T; then the
// public helpers built on it (designSize, designBox, makePath, shortestDuration).
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "evaluator.hpp"
#include "simd_clones.hpp"
#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/euler.hpp"
#include "demand.hpp"

namespace grapple::detumble {
namespace detail {
namespace {


// One sampled constraint |q(x)| <= L with q(x) = c0 + c1 x + c2 x^2 (x = 1/T): the largest
// x' <= x whose whole window [shrink x', x'] (T' in [T, T (1 + margin)]) is admissible, or -1.
// The admissible set of a quadratic band is a union of closed intervals whose ends are roots of
// q = +-L; the window fits in an interval [l, u] below x exactly when shrink u >= l.
inline double largestAdmissibleBelow(double c0, double c1, double c2, double L, double x,
                                     double shrink) {
  const double slack = L * (1.0 + 1e-12);  // a root computed in floating point counts as on it
  const auto admissible = [&](double y) { return std::abs(c0 + y * (c1 + y * c2)) <= slack; };
  const double lo = shrink * x;
  if (admissible(x) && admissible(lo)) {
    // The only interior extremum of q lies in (lo, x) iff q' changes sign there.
    const double d_lo = c1 + 2.0 * c2 * lo, d_x = c1 + 2.0 * c2 * x;
    if (!((d_lo < 0.0) != (d_x < 0.0)) || admissible(-c1 / (2.0 * c2))) return x;
  }
  double r[8];
  int n = 0;
  r[n++] = 0.0;
  for (const double target : {L, -L}) {
    const double c = c0 - target;  // c2 y^2 + c1 y + c = 0
    if (c2 == 0.0) {
      if (c1 != 0.0) r[n++] = -c / c1;
      continue;
    }
    const double disc = c1 * c1 - 4.0 * c2 * c;
    if (disc < 0.0) continue;
    // Stable roots: q = -(b + sign(b) sqrt(disc)) / 2, y1 = q / a, y2 = c / q.
    const double q = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));
    r[n++] = q / c2;
    if (q != 0.0) r[n++] = c / q;
  }
  // Breakpoints in [0, x], ascending; x closes the last segment.
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (r[i] >= 0.0 && r[i] < x) r[m++] = r[i];
  for (int i = 1; i < m; ++i)  // insertion sort of at most 5 values
    for (int j = i; j > 0 && r[j - 1] > r[j]; --j) std::swap(r[j - 1], r[j]);
  r[m++] = x;
  // Walk the segments downwards, merging adjacent admissible ones into intervals [l, u].
  double u = -1.0;
  for (int i = m - 1; i >= 1; --i) {
    const double a = r[i - 1], b = r[i];
    const bool ok = b > a ? admissible(0.5 * (a + b)) : (u >= 0.0);
    if (ok) {
      if (u < 0.0) u = b;
      if (i == 1 && shrink * u >= a) return u;  // the interval reaches down to x = 0
    } else if (u >= 0.0) {
      if (shrink * u >= b) return u;  // interval [b, u] holds the window
      u = -1.0;
    }
  }
  return -1.0;
}

// ok[k] = 1 when constraint k passes largestAdmissibleBelow's first test (admissible at x and
// at shrink x, and no extremum of the quadratic between them): then that function returns x.
// The same expressions as there, so the same answers.
// Returns true when every flag is set.
GRAPPLE_SIMD_CLONES bool fastAdmissible(const double* __restrict c0, const double* __restrict c1,
                           const double* __restrict c2, int n, double slack, double x, double lo,
                           std::int64_t* __restrict ok) {
  std::int64_t all = 1;
  for (int k = 0; k < n; ++k) {
    const double qx = c0[k] + x * (c1[k] + x * c2[k]);
    const double ql = c0[k] + lo * (c1[k] + lo * c2[k]);
    const double d_lo = c1[k] + 2.0 * c2[k] * lo, d_x = c1[k] + 2.0 * c2[k] * x;
    ok[k] = std::int64_t((std::abs(qx) <= slack) & (std::abs(ql) <= slack) &
                                       ((d_lo < 0.0) == (d_x < 0.0)));
    all &= ok[k];
  }
  return all != 0;
}

}  // namespace

Evaluator::Evaluator(const DetumbleProblem& problem, const PsoOptions& options)
    : m_(problem.degree),
      n_(resolvedSamples(options, problem.degree)),
      ns_(n_ + 1),
      I_(problem.inertia_B_kgm2),
      limit_(problem.torque_limit_Nm * (1.0 - options.constraint_margin)),
      T_min_(options.duration_min_s),
      T_max_(options.duration_max_s),
      phi_s_(problem.phi_start_rad),
      w_s_(problem.phi_dot_start_rad_s),
      shrink_(1.0 / (1.0 + options.duration_margin)) {
  const int m = m_, ns = ns_;
  // Degree elevation 4 -> m: Q_j = sum_i C(4,i) C(m-4, j-i) / C(m, j) P_i.
  elevate_.setZero();
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= 4; ++i)
      elevate_(j, i) = binomial(4, i) * binomial(m - 4, j - i) / binomial(m, j);
  // T-parts of the control points: only the quartic's P_1 = phi_s + (T/4) w_s carries T, so
  // B_j = e_j1 w_s / 4 (B_1 = w_s / m).
  A_.setZero();
  B_.setZero();
  for (int j = 0; j <= m; ++j) B_.col(j) = elevate_(j, 1) * w_s_ / 4.0;

  basis0_.assign(ns * (m + 1), 0.0);
  basis1_.assign(ns * (m + 1), 0.0);
  basis2_.assign(ns * (m + 1), 0.0);
  double b0[kMaxDegree + 1], b1[kMaxDegree + 1], b2[kMaxDegree + 1];
  for (int k = 0; k < ns; ++k) {
    const double s = double(k) / n_;
    bernsteinBasis(m, s, b0);
    bernsteinBasis(m - 1, s, b1);
    bernsteinBasis(m - 2, s, b2);
    for (int j = 0; j <= m; ++j) {
      basis0_[j * ns + k] = b0[j];
      // d/ds B_j^m = m (B_(j-1)^(m-1) - B_j^(m-1)).
      basis1_[j * ns + k] = m * ((j >= 1 ? b1[j - 1] : 0.0) - (j <= m - 1 ? b1[j] : 0.0));
      // d2/ds2 B_j^m = m (m-1) (B_(j-2)^(m-2) - 2 B_(j-1)^(m-2) + B_j^(m-2)).
      const double a = (j >= 2 ? b2[j - 2] : 0.0);
      const double b = (j >= 1 && j - 1 <= m - 2 ? b2[j - 1] : 0.0);
      const double c = (j <= m - 2 ? b2[j] : 0.0);
      basis2_[j * ns + k] = m * (m - 1) * (a - 2.0 * b + c);
    }
  }
  for (std::vector<double>* v : {&G0_, &G1_, &G2_, &F0_, &F1_, &F2_, &c0_, &c1_, &c2_})
    v->assign(3 * ns, 0.0);
  ok_.assign(ns, 0);
  diagonal_ = I_(0, 1) == 0.0 && I_(0, 2) == 0.0 && I_(1, 0) == 0.0 && I_(1, 2) == 0.0 &&
              I_(2, 0) == 0.0 && I_(2, 1) == 0.0;
  simpson_.assign(ns, 0.0);
  scratch_.assign(ns, 0.0);
  for (int k = 0; k < ns; ++k) simpson_[k] = (k == 0 || k == n_) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
  for (std::vector<double>* v :
       {&sb_, &cb_, &sg_, &cg_, &sb_ref_, &cb_ref_, &sg_ref_, &cg_ref_, &angle_b_, &angle_g_})
    v->assign(ns, 0.0);
  // setDesign's tables: S = sum_j (e_j0 + e_j1) basis_j phi_s (per angle), H = sum_j (e_j2 +
  // e_j3 + e_j4) basis_j (the weight of phi_f), per derivative order.
  for (std::vector<double>* v : {&S0_, &S1_, &S2_}) v->assign(3 * ns, 0.0);
  for (std::vector<double>* v : {&H0_, &H1_, &H2_}) v->assign(ns, 0.0);
  for (int j = 0; j <= m; ++j) {
    const double es = elevate_(j, 0) + elevate_(j, 1);
    const double ef = elevate_(j, 2) + elevate_(j, 3) + elevate_(j, 4);
    for (int k = 0; k < ns; ++k) {
      H0_[k] += ef * basis0_[j * ns + k];
      H1_[k] += ef * basis1_[j * ns + k];
      H2_[k] += ef * basis2_[j * ns + k];
      for (int c = 0; c < 3; ++c) {
        S0_[c * ns + k] += es * phi_s_(c) * basis0_[j * ns + k];
        S1_[c * ns + k] += es * phi_s_(c) * basis1_[j * ns + k];
        S2_[c * ns + k] += es * phi_s_(c) * basis2_[j * ns + k];
      }
    }
  }
  for (int c = 0; c < 3; ++c)
    for (int j = 0; j <= m; ++j)
      for (int k = 0; k < ns; ++k) {
        G0_[c * ns + k] += basis0_[j * ns + k] * B_(c, j);
        G1_[c * ns + k] += basis1_[j * ns + k] * B_(c, j);
        G2_[c * ns + k] += basis2_[j * ns + k] * B_(c, j);
      }
  trig_depends_on_T_ = (w_s_.y() != 0.0 || w_s_.z() != 0.0);
  G_max_ = 0.0;
  for (int k = ns; k < 3 * ns; ++k) G_max_ = std::max(G_max_, std::abs(G0_[k]));
  // Start of the trig fixed point: per-axis bang-bang time of the initial body momentum.
  const double sb = std::sin(phi_s_.y()), cb = std::cos(phi_s_.y());
  const double sg = std::sin(phi_s_.z()), cg = std::cos(phi_s_.z());
  sb0_ = sb;
  cb0_ = cb;
  sg0_ = sg;
  cg0_ = cg;
  const Eigen::Vector3d w_B = bodyRateFromEulerRates(phi_s_, w_s_);
  const Eigen::Vector3d h_B = I_ * w_B;
  T_hint_ = std::max(T_min_, (h_B.cwiseAbs().cwiseQuotient(limit_)).maxCoeff());
  w1_ = problem.weight_time;
  w2_ = problem.weight_effort;
  h0_sq_ = h_B.squaredNorm();
}

namespace {
// f = a + b v and f += b v over n entries (setDesign's table updates).
GRAPPLE_SIMD_CLONES void affine(int n, const double* __restrict a, const double* __restrict b,
                                double v, double* __restrict f) {
  for (int k = 0; k < n; ++k) f[k] = a[k] + b[k] * v;
}
GRAPPLE_SIMD_CLONES void addScaled(int n, const double* __restrict b, double v,
                                   double* __restrict f) {
  for (int k = 0; k < n; ++k) f[k] += b[k] * v;
}
}  // namespace

void Evaluator::setDesign(const double* x) {
  const int m = m_, ns = ns_;
  const Eigen::Vector3d phi_f(x[0], x[1], x[2]);
  for (int j = 0; j <= m; ++j)
    A_.col(j) = (elevate_(j, 0) + elevate_(j, 1)) * phi_s_ +
                (elevate_(j, 2) + elevate_(j, 3) + elevate_(j, 4)) * phi_f;
  for (int j = 2; j <= m - 3; ++j)
    A_.col(j) += Eigen::Vector3d(x[3 * (j - 1)], x[3 * (j - 1) + 1], x[3 * (j - 1) + 2]);
  // F = sum_j basis_j A_j with A_j = (e_j0 + e_j1) phi_s + (e_j2 + e_j3 + e_j4) phi_f + offset_j:
  // the phi_s part and the phi_f weights per sample are tables of the constructor, so a design
  // costs two multiply-adds per entry (plus one per inner offset for m > 4). Only beta and gamma
  // of F0 enter the torque (through the trig).
  const double* tables[3][3] = {{&S0_[0], &basis0_[0], &H0_[0]},
                                {&S1_[0], &basis1_[0], &H1_[0]},
                                {&S2_[0], &basis2_[0], &H2_[0]}};
  double* outs[3] = {&F0_[0], &F1_[0], &F2_[0]};
  for (int d = 0; d < 3; ++d) {
    const double* __restrict S = tables[d][0];
    const double* __restrict basis = tables[d][1];
    const double* __restrict H = tables[d][2];
    for (int c = d == 0 ? 1 : 0; c < 3; ++c) {
      double* __restrict f = outs[d] + c * ns;
      const double* __restrict sc = S + c * ns;
      const double pf = phi_f(c);
      affine(ns, sc, H, pf, f);
      for (int j = 2; j <= m - 3; ++j) addScaled(ns, basis + j * ns, x[3 * (j - 1) + c], f);
    }
  }
}

void Evaluator::controlPoints(double duration_s, ControlPoints& out) const {
  out.resize(3, m_ + 1);
  out = A_.leftCols(m_ + 1) + duration_s * B_.leftCols(m_ + 1);
}

namespace {
// sin d, cos d for |d| <= 0.05 by their Taylor series to d^9 and d^10 (truncation below 1e-20).
inline void sincosSmall(double d, double& sd, double& cd) {
  // Reciprocals as constants: multiplications instead of divisions.
  constexpr double k6 = 1.0 / 6.0, k20 = 1.0 / 20.0, k42 = 1.0 / 42.0, k72 = 1.0 / 72.0;
  constexpr double k12 = 1.0 / 12.0, k30 = 1.0 / 30.0, k56 = 1.0 / 56.0, k90 = 1.0 / 90.0;
  const double d2 = d * d;
  sd = d * (1.0 - d2 * k6 * (1.0 - d2 * k20 * (1.0 - d2 * k42 * (1.0 - d2 * k72))));
  cd = 1.0 - d2 * 0.5 * (1.0 - d2 * k12 * (1.0 - d2 * k30 * (1.0 - d2 * k56 * (1.0 - d2 * k90))));
}
// sin and cos of angle[k], k = 0..n-1: libm at anchors, angle addition from the last anchor
// while the angle stays within 0.05 rad of it (the path angles vary slowly along s).
inline void sincosAlong(const double* angle, int n, double* s_out, double* c_out) {
  double a_ref = 0.0, s_ref = 0.0, c_ref = 1.0;
  bool have_ref = false;
  for (int k = 0; k < n; ++k) {
    const double d = angle[k] - a_ref;
    if (have_ref && std::abs(d) <= 0.05) {
      double sd, cd;
      sincosSmall(d, sd, cd);
      s_out[k] = s_ref * cd + c_ref * sd;
      c_out[k] = c_ref * cd - s_ref * sd;
    } else {
      a_ref = angle[k];
      s_ref = std::sin(a_ref);
      c_ref = std::cos(a_ref);
      have_ref = true;
      s_out[k] = s_ref;
      c_out[k] = c_ref;
    }
  }
}
}  // namespace

// sin and cos of a0 + d[k] from s0 = sin a0, c0 = cos a0 for |d| <= kAnchoredTrigRange: Taylor
// series of sin d to d^17 and cos d to d^18 (the first omitted terms are below 2e-19 there), no
// branches, so the loop vectorizes.
constexpr double kAnchoredTrigRange = 0.8;
GRAPPLE_SIMD_CLONES void sincosAnchored(const double* __restrict d, int n, double s0, double c0,
                           double* __restrict s_out, double* __restrict c_out) {
  // Horner form with the coefficients (-1)^k / (2k+1)! and (-1)^k / (2k)!.
  constexpr double a1 = -1.0 / 6.0, a2 = 1.0 / 120.0, a3 = -1.0 / 5040.0, a4 = 1.0 / 362880.0,
                   a5 = -1.0 / 39916800.0, a6 = 1.0 / 6227020800.0, a7 = -1.0 / 1307674368000.0,
                   a8 = 1.0 / 355687428096000.0;
  constexpr double b1 = -0.5, b2 = 1.0 / 24.0, b3 = -1.0 / 720.0, b4 = 1.0 / 40320.0,
                   b5 = -1.0 / 3628800.0, b6 = 1.0 / 479001600.0, b7 = -1.0 / 87178291200.0,
                   b8 = 1.0 / 20922789888000.0, b9 = -1.0 / 6402373705728000.0;
  for (int k = 0; k < n; ++k) {
    const double x = d[k], x2 = x * x;
    const double sd =
        x + x * x2 * (a1 + x2 * (a2 + x2 * (a3 + x2 * (a4 + x2 * (a5 + x2 * (a6 + x2 * (a7 + x2 * a8)))))));
    const double cd =
        1.0 + x2 * (b1 + x2 * (b2 + x2 * (b3 + x2 * (b4 + x2 * (b5 + x2 * (b6 + x2 * (b7 + x2 * (b8 + x2 * b9))))))));
    s_out[k] = s0 * cd + c0 * sd;
    c_out[k] = c0 * cd - s0 * sd;
  }
}

// True when every |d[k]| <= r (an integer OR reduction, which vectorizes).
GRAPPLE_SIMD_CLONES bool allWithin(const double* __restrict d, int n, double r) {
  int far = 0;
  for (int k = 0; k < n; ++k) far |= int(std::abs(d[k]) > r);
  return far == 0;
}

void Evaluator::trigAt(double duration_s) {
  const int ns = ns_;
  const double* __restrict Fb = &F0_[ns];
  const double* __restrict Fg = &F0_[2 * ns];
  const double* __restrict Gb = &G0_[ns];
  const double* __restrict Gg = &G0_[2 * ns];
  double* __restrict db = angle_b_.data();
  double* __restrict dg = angle_g_.data();
  // Offsets of beta and gamma from their start values (the anchors, whose sin and cos the
  // constructor computed): the path angles stay near them, so one branch-free series covers
  // every sample; libm with moving anchors otherwise.
  const double b0 = phi_s_.y(), g0 = phi_s_.z();
  for (int k = 0; k < ns; ++k) {
    db[k] = Fb[k] + duration_s * Gb[k] - b0;
    dg[k] = Fg[k] + duration_s * Gg[k] - g0;
  }
  // (A NaN fails no comparison: allWithin would pass it, and libm gives NaN just the same.)
  if (allWithin(db, ns, kAnchoredTrigRange) && allWithin(dg, ns, kAnchoredTrigRange)) {
    sincosAnchored(db, ns, sb0_, cb0_, sb_.data(), cb_.data());
    sincosAnchored(dg, ns, sg0_, cg0_, sg_.data(), cg_.data());
    return;
  }
  for (int k = 0; k < ns; ++k) {
    db[k] += b0;
    dg[k] += g0;
  }
  sincosAlong(db, ns, sb_.data(), cb_.data());
  sincosAlong(dg, ns, sg_.data(), cg_.data());
}

namespace {
// sin, cos of a_k + dT G_k from those of a_k (angle addition, |dT G_k| <= 0.05 rad).
GRAPPLE_SIMD_CLONES void shiftAngles(int n, double dT, const double* __restrict G,
                                     const double* __restrict s_ref,
                                     const double* __restrict c_ref, double* __restrict s_out,
                                     double* __restrict c_out) {
  for (int k = 0; k < n; ++k) {
    double sd, cd;
    sincosSmall(dT * G[k], sd, cd);
    s_out[k] = s_ref[k] * cd + c_ref[k] * sd;
    c_out[k] = c_ref[k] * cd - s_ref[k] * sd;
  }
}
}  // namespace

void Evaluator::trigShift(double duration_s) {
  // sin(b + d) = sin b cos d + cos b sin d with d = (T - T_ref) G_b small (|d| <= 0.05 rad).
  const int ns = ns_;
  const double dT = duration_s - T_ref_;
  shiftAngles(ns, dT, &G0_[ns], sb_ref_.data(), cb_ref_.data(), sb_.data(), cb_.data());
  shiftAngles(ns, dT, &G0_[2 * ns], sg_ref_.data(), cg_ref_.data(), sg_.data(), cg_.data());
}

void Evaluator::trigFor(double duration_s) {
  if (std::abs(duration_s - T_ref_) * G_max_ <= 0.05) {
    trigShift(duration_s);
    return;
  }
  trigAt(duration_s);
  T_ref_ = duration_s;
  sb_ref_ = sb_;
  cb_ref_ = cb_;
  sg_ref_ = sg_;
  cg_ref_ = cg_;
}

namespace {
// The torque coefficients of every sample (Evaluator::coefficients): a free function so that
// it can be compiled twice, for AVX2 and for the x86-64 baseline, and chosen at load time
// (GRAPPLE_SIMD_CLONES). Both do the same IEEE operations in the same order (no FMA), so
// results are bit-identical whichever runs.
template <bool kDiagonal>
[[gnu::always_inline]] inline void coefficientsBody(int ns, const Eigen::Matrix3d& I,
                                                    const double* G1, const double* G2,
                                                    const double* F1, const double* F2,
                                                    const double* sb_in, const double* cb_in,
                                                    const double* sg_in, const double* cg_in,
                                                    double* c0, double* c1, double* c2) {
  const double I00 = I(0, 0), I01 = I(0, 1), I02 = I(0, 2), I10 = I(1, 0), I11 = I(1, 1),
               I12 = I(1, 2), I20 = I(2, 0), I21 = I(2, 1), I22 = I(2, 2);
  // Rows of I times a vector; a diagonal inertia (principal axes, every shipped scenario) skips
  // the zero products (the compiler may not drop 0 * y itself: y could be inf or NaN).
  const auto row0 = [&](double x, double y, double z) {
    if constexpr (kDiagonal) return I00 * x; else return I00 * x + I01 * y + I02 * z;
  };
  const auto row1 = [&](double x, double y, double z) {
    if constexpr (kDiagonal) return I11 * y; else return I10 * x + I11 * y + I12 * z;
  };
  const auto row2 = [&](double x, double y, double z) {
    if constexpr (kDiagonal) return I22 * z; else return I20 * x + I21 * y + I22 * z;
  };
  const double* __restrict G1a = &G1[0];
  const double* __restrict G1b = &G1[ns];
  const double* __restrict G1g = &G1[2 * ns];
  const double* __restrict G2a = &G2[0];
  const double* __restrict G2b = &G2[ns];
  const double* __restrict G2g = &G2[2 * ns];
  const double* __restrict F1a = &F1[0];
  const double* __restrict F1b = &F1[ns];
  const double* __restrict F1g = &F1[2 * ns];
  const double* __restrict F2a = &F2[0];
  const double* __restrict F2b = &F2[ns];
  const double* __restrict F2g = &F2[2 * ns];
  double* __restrict c0x = &c0[0];
  double* __restrict c0y = &c0[ns];
  double* __restrict c0z = &c0[2 * ns];
  double* __restrict c1x = &c1[0];
  double* __restrict c1y = &c1[ns];
  double* __restrict c1z = &c1[2 * ns];
  double* __restrict c2x = &c2[0];
  double* __restrict c2y = &c2[ns];
  double* __restrict c2z = &c2[2 * ns];
  const double* __restrict SB = sb_in;
  const double* __restrict CB = cb_in;
  const double* __restrict SG = sg_in;
  const double* __restrict CG = cg_in;
#pragma GCC ivdep
  for (int k = 0; k < ns; ++k) {
    const double sb = SB[k], cb = CB[k], sg = SG[k], cg = CG[k];
    const double sgcb = sg * cb, cgcb = cg * cb, sgsb = sg * sb, cgsb = cg * sb;
    // Body-frame Euler-rate matrix J_B (w_B = R^T J_phi phi_dot = J_B phi_dot) and its time
    // derivative as a bilinear form Q(p, q) = (dJ_B/dt at rates p) q:
    //   J_B p = (p_g - sb p_a, cg p_b + sg cb p_a, -sg p_b + cg cb p_a)
    //   Q(p, q) = (-cb p_b q_a, (cg cb p_g - sg sb p_b) q_a - sg p_g q_b,
    //              (-sg cb p_g - cg sb p_b) q_a - cg p_g q_b)
    // phi_dot = G1 + F1 x, phi_ddot = G2 x + F2 x^2 (x = 1/T); w_B = u + v x.
    const double ga = G1a[k], gb = G1b[k], gg = G1g[k];
    const double fa = F1a[k], fb = F1b[k], fg = F1g[k];
    const double ux = gg - sb * ga, uy = cg * gb + sgcb * ga, uz = -sg * gb + cgcb * ga;
    const double vx = fg - sb * fa, vy = cg * fb + sgcb * fa, vz = -sg * fb + cgcb * fa;
    // J_B G2, J_B F2.
    const double pa = G2a[k], pb = G2b[k], pg = G2g[k];
    const double qa = F2a[k], qb = F2b[k], qg = F2g[k];
    const double jgx = pg - sb * pa, jgy = cg * pb + sgcb * pa, jgz = -sg * pb + cgcb * pa;
    const double jfx = qg - sb * qa, jfy = cg * qb + sgcb * qa, jfz = -sg * qb + cgcb * qa;
    // Q(G1, G1), Q(G1, F1) + Q(F1, G1), Q(F1, F1).
    const auto Qx = [&](double p_b, double q_a) { return -cb * p_b * q_a; };
    const auto Qy = [&](double p_b, double p_g, double q_a, double q_b) {
      return (cgcb * p_g - sgsb * p_b) * q_a - sg * p_g * q_b;
    };
    const auto Qz = [&](double p_b, double p_g, double q_a, double q_b) {
      return (-sgcb * p_g - cgsb * p_b) * q_a - cg * p_g * q_b;
    };
    const double q00x = Qx(gb, ga), q00y = Qy(gb, gg, ga, gb), q00z = Qz(gb, gg, ga, gb);
    const double q01x = Qx(gb, fa) + Qx(fb, ga);
    const double q01y = Qy(gb, gg, fa, fb) + Qy(fb, fg, ga, gb);
    const double q01z = Qz(gb, gg, fa, fb) + Qz(fb, fg, ga, gb);
    const double q11x = Qx(fb, fa), q11y = Qy(fb, fg, fa, fb), q11z = Qz(fb, fg, fa, fb);
    // I u, I v.
    const double Iux = row0(ux, uy, uz), Iuy = row1(ux, uy, uz),
                 Iuz = row2(ux, uy, uz);
    const double Ivx = row0(vx, vy, vz), Ivy = row1(vx, vy, vz),
                 Ivz = row2(vx, vy, vz);
    // c0 = I Q(G1,G1) + u x Iu
    c0x[k] = row0(q00x, q00y, q00z) + (uy * Iuz - uz * Iuy);
    c0y[k] = row1(q00x, q00y, q00z) + (uz * Iux - ux * Iuz);
    c0z[k] = row2(q00x, q00y, q00z) + (ux * Iuy - uy * Iux);
    // c1 = I (J_B G2 + Q(G1,F1) + Q(F1,G1)) + u x Iv + v x Iu
    const double ax = jgx + q01x, ay = jgy + q01y, az = jgz + q01z;
    c1x[k] = row0(ax, ay, az) + (uy * Ivz - uz * Ivy) + (vy * Iuz - vz * Iuy);
    c1y[k] = row1(ax, ay, az) + (uz * Ivx - ux * Ivz) + (vz * Iux - vx * Iuz);
    c1z[k] = row2(ax, ay, az) + (ux * Ivy - uy * Ivx) + (vx * Iuy - vy * Iux);
    // c2 = I (J_B F2 + Q(F1,F1)) + v x Iv
    const double bx = jfx + q11x, by = jfy + q11y, bz = jfz + q11z;
    c2x[k] = row0(bx, by, bz) + (vy * Ivz - vz * Ivy);
    c2y[k] = row1(bx, by, bz) + (vz * Ivx - vx * Ivz);
    c2z[k] = row2(bx, by, bz) + (vx * Ivy - vy * Ivx);
  }
}

GRAPPLE_SIMD_CLONES void coefficientsKernel(int ns, const Eigen::Matrix3d& I, const double* G1,
                                            const double* G2, const double* F1, const double* F2,
                                            const double* sb_in, const double* cb_in,
                                            const double* sg_in, const double* cg_in, double* c0,
                                            double* c1, double* c2) {
  coefficientsBody<false>(ns, I, G1, G2, F1, F2, sb_in, cb_in, sg_in, cg_in, c0, c1, c2);
}
GRAPPLE_SIMD_CLONES void coefficientsKernelDiagonal(int ns, const Eigen::Matrix3d& I,
                                                    const double* G1, const double* G2,
                                                    const double* F1, const double* F2,
                                                    const double* sb_in, const double* cb_in,
                                                    const double* sg_in, const double* cg_in,
                                                    double* c0, double* c1, double* c2) {
  coefficientsBody<true>(ns, I, G1, G2, F1, F2, sb_in, cb_in, sg_in, cg_in, c0, c1, c2);
}
}  // namespace

void Evaluator::coefficients() {
  (diagonal_ ? coefficientsKernelDiagonal : coefficientsKernel)(ns_, I_, G1_.data(), G2_.data(), F1_.data(), F2_.data(), sb_.data(),
                     cb_.data(), sg_.data(), cg_.data(), c0_.data(), c1_.data(), c2_.data());
}

namespace {
// w[k] (tau_x^2 + tau_y^2 + tau_z^2) at sample k into out (vectorizes; the caller sums in order).
GRAPPLE_SIMD_CLONES void weightedSquares(int ns, const double* __restrict c0,
                                         const double* __restrict c1,
                                         const double* __restrict c2, const double* __restrict w,
                                         double x, double* __restrict out) {
  for (int k = 0; k < ns; ++k) {
    double sq = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double tau = c0[i * ns + k] + x * (c1[i * ns + k] + x * c2[i * ns + k]);
      sq += tau * tau;
    }
    out[k] = w[k] * sq;
  }
}
}  // namespace

double Evaluator::effortFromCoefficients(double x) const {
  // Composite Simpson on s in [0, 1] (n even); int_0^T f dt = T int_0^1 f ds.
  const int ns = ns_;
  weightedSquares(ns, c0_.data(), c1_.data(), c2_.data(), simpson_.data(), x, scratch_.data());
  double sum = 0.0;
  for (int k = 0; k < ns; ++k) sum += scratch_[k];
  return (sum / (3.0 * n_)) / x;
}

double Evaluator::effortAt(double duration_s) {
  trigAt(duration_s);
  coefficients();
  return effortFromCoefficients(1.0 / duration_s);
}

bool Evaluator::admissibleAt(double duration_s) {
  trigAt(duration_s);
  coefficients();
  const double x = 1.0 / duration_s;
  for (int k = 0; k <= n_; ++k)
    for (int i = 0; i < 3; ++i)
      if (largestAdmissibleBelow(c0_[i * ns_ + k], c1_[i * ns_ + k], c2_[i * ns_ + k], limit_(i), x,
                                 shrink_) != x)
        return false;
  return true;
}

double Evaluator::costLowerBound(double T) const {
  // w1 T' + c / T' (c = 0.98 w2 h0^2) is smallest at T' = sqrt(c / w1); over T' >= T:
  const double c = 0.98 * w2_ * h0_sq_;
  if (w1_ > 0.0 && T * T * w1_ < c) return 2.0 * std::sqrt(w1_ * c);
  return w1_ * T + c / T;
}

bool Evaluator::search(double& duration_s, double& effort, int& iterations, double cost_cutoff,
                       bool* abandoned) {
  if (abandoned) *abandoned = false;
  const bool may_abandon = !trig_depends_on_T_ && cost_cutoff < std::numeric_limits<double>::infinity();
  constexpr int kMaxFixedPoint = 12;
  const double x_cap = 1.0 / T_min_, x_floor = 1.0 / T_max_;
  double T = T_hint_;
  double iterates[kMaxFixedPoint];
  double T_prev = 0.0, F_prev = 0.0;
  if (!trig_depends_on_T_) trigAt(T);
  T_ref_ = -1e300;  // the reference trig belongs to the previous design
  for (iterations = 1; iterations <= kMaxFixedPoint; ++iterations) {
    if (trig_depends_on_T_) trigFor(T);
    coefficients();
    // Largest x (shortest T) admissible for every sample and axis: sweep the constraints,
    // lowering x to each one's largest admissible point, until a full pass changes nothing.
    // x only decreases and lands on root values, so this terminates.
    double x = x_cap;
    // The constraint that bound the previous search first: x then starts near the answer and
    // most constraints pass the fast window test (only the order changes, not the result).
    if (binding_ >= 0) {
      const int j = binding_, i = j / ns_;
      x = largestAdmissibleBelow(c0_[j], c1_[j], c2_[j], limit_(i), x, shrink_);
      if (x < 0.0) x = x_cap;  // no admissible point for it at all: let the sweep decide
    }
    bool settled = false;
    for (int pass = 0; pass < 256 && !settled && x >= x_floor; ++pass) {
      settled = true;
      for (int i = 0; i < 3; ++i) {
        // The fast test of largestAdmissibleBelow for the rest of this axis at once (it
        // vectorizes); only the constraints it does not pass go through the full test. After x
        // moves, the flags of the remaining samples are recomputed at the new x.
        const int base = i * ns_;
        const double slack = limit_(i) * (1.0 + 1e-12);
        if (fastAdmissible(&c0_[base], &c1_[base], &c2_[base], ns_, slack, x, shrink_ * x,
                           &ok_[0]))
          continue;
        for (int k = 0; k <= n_ && x >= x_floor; ++k) {
          if (ok_[k]) continue;
          const int j = base + k;
          const double xn = largestAdmissibleBelow(c0_[j], c1_[j], c2_[j], limit_(i), x, shrink_);
          if (xn != x) {
            x = xn;
            settled = false;
            binding_ = j;
            // x only decreases: 1/x bounds the final T from below, so the cost too.
            if (may_abandon && x > 0.0 && costLowerBound(1.0 / x) >= cost_cutoff) {
              *abandoned = true;
              return false;
            }
            if (k < n_)
              fastAdmissible(&c0_[j + 1], &c1_[j + 1], &c2_[j + 1], n_ - k, slack, x,
                             shrink_ * x, &ok_[k + 1]);
          }
        }
      }
    }
    if (!settled || !(x >= x_floor) || x <= 0.0) return false;  // none in [T_min, T_max]
    const double T_new = 1.0 / x;                               // Phi(T)
    const bool done = !trig_depends_on_T_ || std::abs(T_new - T) <= 1e-12 * T_new;
    iterates[iterations - 1] = T_new;
    if (!done) {
      // Secant step on F(T) = Phi(T) - T (the plain iteration converges only linearly), kept
      // when it stays within a factor 2 of Phi(T); otherwise the plain step.
      const double F = T_new - T;
      double T_next = T_new;
      if (iterations > 1 && F != F_prev) {
        const double Ts = T - F * (T - T_prev) / (F - F_prev);
        if (Ts > 0.5 * T_new && Ts < 2.0 * T_new) T_next = Ts;
      }
      T_prev = T;
      F_prev = F;
      T = T_next;
      continue;
    }
    T = T_new;
    {
      // The coefficients were computed with trig at the previous T, which equals T here (to
      // 1e-12 relative) or does not depend on it.
      duration_s = T;
      effort = effortFromCoefficients(x);
      return std::isfinite(effort);
    }
  }
  // No fixed point (the shortest T jumps between admissible islands as the trig terms move):
  // the shortest iterate that is admissible with its own trig terms, if any. Admissible, but
  // not proven shortest.
  std::sort(iterates, iterates + kMaxFixedPoint);
  for (const double Tc : iterates)
    if (admissibleAt(Tc)) {
      duration_s = Tc;
      effort = effortFromCoefficients(1.0 / Tc);
      return std::isfinite(effort);
    }
  return false;
}

}  // namespace detail

int designSize(int degree) { return 3 * (degree - 3); }

int resolvedSamples(const PsoOptions& options, int degree) {
  return options.constraint_samples > 0 ? options.constraint_samples : std::max(32, 8 * degree);
}

void designBox(const DetumbleProblem& problem, Eigen::Ref<Eigen::VectorXd> lower,
               Eigen::Ref<Eigen::VectorXd> upper) {
  const int n = designSize(problem.degree);
  GRAPPLE_DEMAND(lower.size() == n && upper.size() == n, "bounds of the design size");
  lower.head<3>() = problem.phi_f_lower_rad;
  upper.head<3>() = problem.phi_f_upper_rad;
  for (int j = 3; j < n; j += 3) {
    lower.segment<3>(j) = -problem.inner_offset_max_rad;
    upper.segment<3>(j) = problem.inner_offset_max_rad;
  }
}

BezierPath makePath(const DetumbleProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& design,
                    double duration_s) {
  PsoOptions options;
  options.constraint_samples = 8;  // tables unused here, keep them small
  detail::Evaluator ev(problem, options);
  GRAPPLE_DEMAND(design.size() == ev.designSize(), "a design of the evaluator's size");
  ev.setDesign(design.data());
  BezierPath path;
  path.degree = problem.degree;
  path.duration_s = duration_s;
  ev.controlPoints(duration_s, path.control_points);
  return path;
}

DurationSearch shortestDuration(const DetumbleProblem& problem, const PsoOptions& options,
                                const Eigen::Ref<const Eigen::VectorXd>& design) {
  validate(problem, options);
  detail::Evaluator ev(problem, options);
  if (design.size() != ev.designSize())
    throw DetumbleError("shortestDuration: design has " + std::to_string(design.size()) +
                        " entries, degree " + std::to_string(problem.degree) + " needs " +
                        std::to_string(ev.designSize()));
  ev.setDesign(design.data());
  DurationSearch out;
  out.ok = ev.search(out.duration_s, out.effort, out.fixed_point_iterations);
  return out;
}

}  // namespace grapple::detumble

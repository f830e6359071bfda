#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "evaluator.hpp"
#include "grapple/detumble/detumble.hpp"

namespace grapple::detumble {
namespace detail {
namespace {

double binomial(int n, int k) {
  if (k < 0 || k > n) return 0.0;
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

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
    if (c2 == 0.0) return x;
    const double xv = -c1 / (2.0 * c2);  // the only interior extremum of q
    if (!(xv > lo && xv < x) || admissible(xv)) return x;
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

}  // namespace

Evaluator::Evaluator(const DetumbleProblem& problem, const PsoOptions& options)
    : m_(problem.degree),
      n_(resolvedSamples(options, problem.degree)),
      I_(problem.inertia_B_kgm2),
      limit_(problem.torque_limit_Nm * (1.0 - options.constraint_margin)),
      T_min_(options.duration_min_s),
      T_max_(options.duration_max_s),
      phi_s_(problem.phi_start_rad),
      w_s_(problem.phi_dot_start_rad_s),
      shrink_(1.0 / (1.0 + options.duration_margin)) {
  const int m = m_;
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

  const int ns = n_ + 1;
  basis0_.assign(ns * (m + 1), 0.0);
  basis1_.assign(ns * (m + 1), 0.0);
  basis2_.assign(ns * (m + 1), 0.0);
  double b0[kMaxDegree + 1], b1[kMaxDegree + 1], b2[kMaxDegree + 1];
  for (int k = 0; k < ns; ++k) {
    const double s = double(k) / n_;
    bernsteinBasis(m, s, b0);
    bernsteinBasis(m - 1, s, b1);
    bernsteinBasis(m - 2, s, b2);
    double* r0 = &basis0_[k * (m + 1)];
    double* r1 = &basis1_[k * (m + 1)];
    double* r2 = &basis2_[k * (m + 1)];
    for (int j = 0; j <= m; ++j) {
      r0[j] = b0[j];
      // d/ds B_j^m = m (B_(j-1)^(m-1) - B_j^(m-1)).
      r1[j] = m * ((j >= 1 ? b1[j - 1] : 0.0) - (j <= m - 1 ? b1[j] : 0.0));
      // d2/ds2 B_j^m = m (m-1) (B_(j-2)^(m-2) - 2 B_(j-1)^(m-2) + B_j^(m-2)).
      const double a = (j >= 2 ? b2[j - 2] : 0.0);
      const double b = (j >= 1 && j - 1 <= m - 2 ? b2[j - 1] : 0.0);
      const double c = (j <= m - 2 ? b2[j] : 0.0);
      r2[j] = m * (m - 1) * (a - 2.0 * b + c);
    }
  }
  G0_.assign(ns, Eigen::Vector3d::Zero());
  G1_ = G0_;
  G2_ = G0_;
  F0_ = G0_;
  F1_ = G0_;
  F2_ = G0_;
  c0_ = G0_;
  c1_ = G0_;
  c2_ = G0_;
  for (int k = 0; k < ns; ++k)
    for (int j = 0; j <= m; ++j) {
      G0_[k] += basis0_[k * (m + 1) + j] * B_.col(j);
      G1_[k] += basis1_[k * (m + 1) + j] * B_.col(j);
      G2_[k] += basis2_[k * (m + 1) + j] * B_.col(j);
    }
  sb_.assign(ns, 0.0);
  cb_ = sb_;
  sg_ = sb_;
  cg_ = sb_;
  trig_depends_on_T_ = (w_s_.y() != 0.0 || w_s_.z() != 0.0);
  // Start of the trig fixed point: per-axis bang-bang time of the initial body momentum.
  const double sb = std::sin(phi_s_.y()), cb = std::cos(phi_s_.y());
  const double sg = std::sin(phi_s_.z()), cg = std::cos(phi_s_.z());
  const Eigen::Vector3d w_B(w_s_.z() - sb * w_s_.x(), cg * w_s_.y() + sg * cb * w_s_.x(),
                            -sg * w_s_.y() + cg * cb * w_s_.x());
  const Eigen::Vector3d h_B = I_ * w_B;
  T_hint_ = std::max(T_min_, (h_B.cwiseAbs().cwiseQuotient(limit_)).maxCoeff());
}

void Evaluator::setDesign(const double* x) {
  const int m = m_;
  const Eigen::Vector3d phi_f(x[0], x[1], x[2]);
  for (int j = 0; j <= m; ++j)
    A_.col(j) = (elevate_(j, 0) + elevate_(j, 1)) * phi_s_ +
                (elevate_(j, 2) + elevate_(j, 3) + elevate_(j, 4)) * phi_f;
  for (int j = 2; j <= m - 3; ++j)
    A_.col(j) += Eigen::Vector3d(x[3 * (j - 1)], x[3 * (j - 1) + 1], x[3 * (j - 1) + 2]);
  const int ns = n_ + 1;
  for (int k = 0; k < ns; ++k) {
    const double* r0 = &basis0_[k * (m + 1)];
    const double* r1 = &basis1_[k * (m + 1)];
    const double* r2 = &basis2_[k * (m + 1)];
    Eigen::Vector3d f0 = Eigen::Vector3d::Zero(), f1 = f0, f2 = f0;
    for (int j = 0; j <= m; ++j) {
      f0 += r0[j] * A_.col(j);
      f1 += r1[j] * A_.col(j);
      f2 += r2[j] * A_.col(j);
    }
    F0_[k] = f0;
    F1_[k] = f1;
    F2_[k] = f2;
  }
}

void Evaluator::controlPoints(double duration_s, ControlPoints& out) const {
  out.resize(3, m_ + 1);
  out = A_.leftCols(m_ + 1) + duration_s * B_.leftCols(m_ + 1);
}

void Evaluator::trigAt(double duration_s) {
  const int ns = n_ + 1;
  for (int k = 0; k < ns; ++k) {
    const double b = F0_[k].y() + duration_s * G0_[k].y();
    const double g = F0_[k].z() + duration_s * G0_[k].z();
    sb_[k] = std::sin(b);
    cb_[k] = std::cos(b);
    sg_[k] = std::sin(g);
    cg_[k] = std::cos(g);
  }
}

void Evaluator::coefficients() {
  const int ns = n_ + 1;
  for (int k = 0; k < ns; ++k) {
    const double sb = sb_[k], cb = cb_[k], sg = sg_[k], cg = cg_[k];
    // Body-frame Euler-rate matrix J_B (w_B = R^T J_phi phi_dot = J_B phi_dot) and its
    // derivative as a bilinear form Q(p, q) = (dJ_B/dt at rates p) q.
    const auto JB = [&](const Eigen::Vector3d& p) {
      return Eigen::Vector3d(p.z() - sb * p.x(), cg * p.y() + sg * cb * p.x(),
                             -sg * p.y() + cg * cb * p.x());
    };
    const auto Q = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
      return Eigen::Vector3d(-cb * p.y() * q.x(),
                             (cg * cb * p.z() - sg * sb * p.y()) * q.x() - sg * p.z() * q.y(),
                             (-sg * cb * p.z() - cg * sb * p.y()) * q.x() - cg * p.z() * q.y());
    };
    // phi_dot = G1 + F1 x, phi_ddot = G2 x + F2 x^2 (x = 1/T); w_B = u + v x.
    const Eigen::Vector3d& G1 = G1_[k];
    const Eigen::Vector3d& F1 = F1_[k];
    const Eigen::Vector3d u = JB(G1), v = JB(F1);
    const Eigen::Vector3d Iu = I_ * u, Iv = I_ * v;
    c0_[k] = I_ * Q(G1, G1) + u.cross(Iu);
    c1_[k] = I_ * (JB(G2_[k]) + Q(G1, F1) + Q(F1, G1)) + u.cross(Iv) + v.cross(Iu);
    c2_[k] = I_ * (JB(F2_[k]) + Q(F1, F1)) + v.cross(Iv);
  }
}

double Evaluator::effortFromCoefficients(double x) const {
  // Composite Simpson on s in [0, 1] (n even); int_0^T f dt = T int_0^1 f ds.
  double sum = 0.0;
  for (int k = 0; k <= n_; ++k) {
    const Eigen::Vector3d tau = c0_[k] + x * (c1_[k] + x * c2_[k]);
    const double wgt = (k == 0 || k == n_) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    sum += wgt * tau.squaredNorm();
  }
  return (sum / (3.0 * n_)) / x;
}

double Evaluator::effortAt(double duration_s) {
  trigAt(duration_s);
  coefficients();
  return effortFromCoefficients(1.0 / duration_s);
}

bool Evaluator::search(double& duration_s, double& effort, int& iterations) {
  constexpr int kMaxFixedPoint = 60;
  const double x_cap = 1.0 / T_min_, x_floor = 1.0 / T_max_;
  double T = T_hint_;
  if (!trig_depends_on_T_) trigAt(T);
  for (iterations = 1; iterations <= kMaxFixedPoint; ++iterations) {
    if (trig_depends_on_T_) trigAt(T);
    coefficients();
    // Largest x (shortest T) admissible for every sample and axis: sweep the constraints,
    // lowering x to each one's largest admissible point, until a full pass changes nothing.
    // x only decreases and lands on root values, so this terminates.
    double x = x_cap;
    bool settled = false;
    for (int pass = 0; pass < 256 && !settled && x >= x_floor; ++pass) {
      settled = true;
      for (int k = 0; k <= n_ && x >= x_floor; ++k)
        for (int i = 0; i < 3; ++i) {
          const double xn =
              largestAdmissibleBelow(c0_[k](i), c1_[k](i), c2_[k](i), limit_(i), x, shrink_);
          if (xn != x) {
            x = xn;
            settled = false;
          }
        }
    }
    if (!settled || !(x >= x_floor) || x <= 0.0) return false;  // none in [T_min, T_max]
    const double T_new = 1.0 / x;
    const bool done = !trig_depends_on_T_ || std::abs(T_new - T) <= 1e-13 * T_new;
    T = T_new;
    if (done) {
      // The coefficients were computed with trig at the previous T, which equals T here (to
      // 1e-13 relative) or does not depend on it.
      duration_s = T;
      effort = effortFromCoefficients(x);
      return std::isfinite(effort);
    }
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
  if (lower.size() != n || upper.size() != n) std::abort();  // caller's invariant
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
  if (design.size() != ev.designSize()) std::abort();  // caller's invariant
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

#include "grapple/detumble/torque_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "grapple/detumble/euler.hpp"
#include "demand.hpp"

namespace grapple::detumble {
namespace {

// Differences of the control points, scaled to time derivatives: D_k = m!/(m-k)! Delta^k P / T^k.
struct PathDerivatives {
  int m = 0;
  double T = 0.0;
  Eigen::Matrix<double, 3, kMaxDegree + 1> d[4];

  explicit PathDerivatives(const BezierPath& path) : m(path.degree), T(path.duration_s) {
    GRAPPLE_DEMAND(m >= 3 && m <= kMaxDegree && T > 0.0, "a built path: degree 3..kMaxDegree, duration > 0");
    for (int j = 0; j <= m; ++j) d[0].col(j) = path.control_points.col(j);
    for (int k = 1; k <= 3; ++k) {
      const int deg_prev = m - k + 1;  // degree of level k-1 (deg_prev + 1 points)
      for (int j = 0; j < deg_prev; ++j)
        d[k].col(j) = (d[k - 1].col(j + 1) - d[k - 1].col(j)) * (double(deg_prev) / T);
    }
  }
  Eigen::Vector3d eval(int k, double s) const {
    double basis[kMaxDegree + 1];
    const int n = m - k;
    bernsteinBasis(n, s, basis);
    Eigen::Vector3d out = Eigen::Vector3d::Zero();
    for (int j = 0; j <= n; ++j) out += basis[j] * d[k].col(j);
    return out;
  }
  // sup over the path of |d^k phi_i / dt^k| (convex hull of the scaled difference points).
  Eigen::Vector3d sup(int k) const {
    return d[k].leftCols(m - k + 1).cwiseAbs().rowwise().maxCoeff();
  }
};

// tau_B at s. Body-frame rates straight from the Euler rates (only beta and gamma enter, so two
// sin/cos pairs per sample instead of the rotation and both Euler-rate matrices):
//   w_B = (g' - sb a', cg b' + sg cb a', -sg b' + cg cb a') = R^T J_phi phi_dot,
// and w_dot_B its time derivative. BezierPath::torqueB computes the same through R^T J_phi
// (tests compare the two).
Eigen::Vector3d torqueAt(const PathDerivatives& pd, const Eigen::Matrix3d& I, double s) {
  const Eigen::Vector3d a = pd.eval(0, s), ad = pd.eval(1, s), add = pd.eval(2, s);
  const double sb = std::sin(a.y()), cb = std::cos(a.y());
  const double sg = std::sin(a.z()), cg = std::cos(a.z());
  const double da = ad.x(), db = ad.y(), dg = ad.z();
  const Eigen::Vector3d w(dg - sb * da, cg * db + sg * cb * da, -sg * db + cg * cb * da);
  const Eigen::Vector3d wd(add.z() - sb * add.x() - cb * db * da,
                           cg * add.y() + sg * cb * add.x() - sg * dg * db +
                               (cg * cb * dg - sg * sb * db) * da,
                           -sg * add.y() + cg * cb * add.x() - cg * dg * db +
                               (-sg * cb * dg - cg * sb * db) * da);
  return eulerTorque(I, w, wd);
}

double lipschitzFrom(const PathDerivatives& pd, const Eigen::Matrix3d& I) {
  const Eigen::Vector3d A1 = pd.sup(1), A2 = pd.sup(2), A3 = pd.sup(3);
  // w_B = c1(b,c) a_dot + c2(c) b_dot + e1 g_dot with unit columns c1 = (-sb, sg cb, cg cb),
  // c2 = (0, cg, -sg); |dc1/dt| <= |b_dot| + |g_dot|, |dc2/dt| = |g_dot|,
  // |d2c1/dt2| <= (|b_dot| + |g_dot|)^2 + |b_ddot| + |g_ddot|, |d2c2/dt2| <= g_dot^2 + |g_ddot|.
  const double a1 = A1.x(), b1 = A1.y(), g1 = A1.z();
  const double a2 = A2.x(), b2 = A2.y(), g2 = A2.z();
  const double W0 = a1 + b1 + g1;
  const double W1 = (a2 + b2 + g2) + a1 * (b1 + g1) + b1 * g1;
  const double W2 = A3.sum() + 2.0 * (a2 * (b1 + g1) + b2 * g1) +
                    a1 * ((b1 + g1) * (b1 + g1) + b2 + g2) + b1 * (g1 * g1 + g2);
  // ||I||_2 <= max absolute row sum for a symmetric matrix.
  const double Inorm = I.cwiseAbs().rowwise().sum().maxCoeff();
  return Inorm * W2 + 2.0 * Inorm * W0 * W1;
}

struct Checker {
  const PathDerivatives& pd;
  const Eigen::Matrix3d& I;
  const Eigen::Vector3d& limit;
  double L_s;  // Lipschitz constant per unit of s: L * T
  int max_depth;
  TorqueCheck& out;
  bool violated = false;

  Eigen::Vector3d sample(double s) {
    const Eigen::Vector3d tau = torqueAt(pd, I, s).cwiseAbs();
    ++out.evaluations;
    out.max_sampled_Nm = out.max_sampled_Nm.cwiseMax(tau);
    if ((tau.array() > limit.array()).any()) violated = true;
    return tau;
  }
  void interval(double sa, double sb, const Eigen::Vector3d& fa, const Eigen::Vector3d& fb,
                int depth) {
    const Eigen::Vector3d bound = (0.5 * (fa + fb)).array() + 0.5 * L_s * (sb - sa);
    if ((bound.array() <= limit.array()).all() || violated || depth >= max_depth) {
      out.upper_bound_Nm = out.upper_bound_Nm.cwiseMax(bound);
      return;
    }
    const double sm = 0.5 * (sa + sb);
    const Eigen::Vector3d fm = sample(sm);
    interval(sa, sm, fa, fm, depth + 1);
    interval(sm, sb, fm, fb, depth + 1);
  }
};

}  // namespace

double torqueLipschitzBound(const BezierPath& path, const Eigen::Matrix3d& inertia_B_kgm2) {
  return lipschitzFrom(PathDerivatives(path), inertia_B_kgm2);
}

TorqueCheck checkTorque(const BezierPath& path, const Eigen::Matrix3d& inertia_B_kgm2,
                        const Eigen::Vector3d& limit_Nm, int intervals, int max_depth) {
  TorqueCheck out;
  const PathDerivatives pd(path);
  out.lipschitz_Nm_s = lipschitzFrom(pd, inertia_B_kgm2);
  if (intervals < 1) intervals = 1;
  Checker c{pd, inertia_B_kgm2, limit_Nm, out.lipschitz_Nm_s * path.duration_s, max_depth, out};
  Eigen::Vector3d fa = c.sample(0.0);
  for (int k = 0; k < intervals; ++k) {
    const double sa = double(k) / intervals, sb = double(k + 1) / intervals;
    const Eigen::Vector3d fb = c.sample(sb);
    c.interval(sa, sb, fa, fb, 0);
    fa = fb;
  }
  out.certified = !c.violated && (out.upper_bound_Nm.array() <= limit_Nm.array()).all();
  return out;
}

}  // namespace grapple::detumble

#include "grapple/detumble/bezier_path.hpp"

#include <algorithm>
#include <cstdlib>

#include "grapple/detumble/euler.hpp"
#include "demand.hpp"

namespace grapple::detumble {

double binomial(int n, int k) {
  if (k < 0 || k > n) return 0.0;
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

void bernsteinBasis(int n, double s, double* out) {
  // Triangle recurrence B_j^k = (1-s) B_j^(k-1) + s B_(j-1)^(k-1): stable, no binomials.
  const double u = 1.0 - s;
  out[0] = 1.0;
  for (int k = 1; k <= n; ++k) {
    double saved = 0.0;
    for (int j = 0; j < k; ++j) {
      const double tmp = out[j];
      out[j] = saved + u * tmp;
      saved = s * tmp;
    }
    out[k] = saved;
  }
}

Eigen::Vector3d BezierPath::derivativeS(int k, double s) const {
  GRAPPLE_DEMAND(degree >= k && k >= 0 && k <= 3 && degree <= kMaxDegree,
                 "a derivative order 0..3 of a path of degree <= kMaxDegree");
  // d^k/ds^k = m!/(m-k)! sum_j B_j^(m-k)(s) Delta^k P_j.
  Eigen::Matrix<double, 3, kMaxDegree + 1> d;
  const int m = degree;
  for (int j = 0; j <= m; ++j) d.col(j) = control_points.col(j);
  double factor = 1.0;
  for (int level = 0; level < k; ++level) {
    const int n = m - level;
    for (int j = 0; j < n; ++j) d.col(j) = d.col(j + 1) - d.col(j);
    factor *= n;
  }
  double basis[kMaxDegree + 1];
  const int n = m - k;
  bernsteinBasis(n, s, basis);
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int j = 0; j <= n; ++j) out += basis[j] * d.col(j);
  return factor * out;
}

namespace {
double normalized(const BezierPath& p, double t) { return std::clamp(t / p.duration_s, 0.0, 1.0); }
}  // namespace

Eigen::Vector3d BezierPath::phi(double t) const { return derivativeS(0, normalized(*this, t)); }

Eigen::Vector3d BezierPath::phiDot(double t) const {
  if (t > duration_s) return Eigen::Vector3d::Zero();
  return derivativeS(1, normalized(*this, t)) / duration_s;
}

Eigen::Vector3d BezierPath::phiDdot(double t) const {
  if (t > duration_s) return Eigen::Vector3d::Zero();
  return derivativeS(2, normalized(*this, t)) / (duration_s * duration_s);
}

Eigen::Vector3d BezierPath::phiDddot(double t) const {
  if (t > duration_s) return Eigen::Vector3d::Zero();
  return derivativeS(3, normalized(*this, t)) / (duration_s * duration_s * duration_s);
}

Eigen::Vector3d BezierPath::wI(double t) const {
  const Eigen::Vector3d a = phi(t);
  return eulerRateToInertial(a) * phiDot(t);
}

Eigen::Vector3d BezierPath::wDotI(double t) const {
  const Eigen::Vector3d a = phi(t);
  const Eigen::Vector3d ad = phiDot(t);
  return eulerRateToInertialDot(a, ad) * ad + eulerRateToInertial(a) * phiDdot(t);
}

Eigen::Vector3d BezierPath::wB(double t) const { return rotationZyx(phi(t)).transpose() * wI(t); }

Eigen::Vector3d BezierPath::wDotB(double t) const {
  // d/dt (R^T w_I) = R^T w_dot_I + R^T [w_I]x^T w_I = R^T w_dot_I (the second term vanishes).
  return rotationZyx(phi(t)).transpose() * wDotI(t);
}

Eigen::Vector3d BezierPath::torqueB(double t, const Eigen::Matrix3d& inertia_B_kgm2) const {
  const Eigen::Matrix3d Rt = rotationZyx(phi(t)).transpose();
  return eulerTorque(inertia_B_kgm2, Rt * wI(t), Rt * wDotI(t));
}

}  // namespace grapple::detumble

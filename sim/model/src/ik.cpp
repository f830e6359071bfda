// Inverse kinematics with the base pose held: damped least squares on the joint columns of the
// point Jacobian, step capped, joint limits enforced by clamping. No allocation (Data buffers).
#include <algorithm>
#include <cmath>
#include <grapple/model/model.hpp>

namespace grapple::model {
namespace {

template <int Rows>
IkResult solve(const Model& model, Data& d, State& s, const PointRef& pt,
               const Eigen::Isometry3d& X_target, const IkOptions& o) {
  model.checkState(s);
  const int nj = model.nj();
  IkResult res;
  for (int it = 0;; ++it) {
    forwardKinematics(model, d, s);
    const Eigen::Isometry3d X = pointPose(model, d, pt);
    Eigen::Matrix<double, Rows, 1> e;
    e.template head<3>() = X_target.translation() - X.translation();
    double err_p = e.template head<3>().norm(), err_r = 0.0;
    if constexpr (Rows == 6) {
      const Eigen::AngleAxisd aa(Eigen::Matrix3d(X_target.linear() * X.linear().transpose()));
      e.template tail<3>() = aa.angle() * aa.axis();
      err_r = e.template tail<3>().norm();
    }
    res.error = err_p + err_r;
    res.iterations = it;
    if (err_p <= o.tolerance_m && err_r <= o.tolerance_rad) {
      res.converged = true;
      return res;
    }
    if (it >= o.max_iterations) return res;
    pointJacobian(model, d, pt, d.J);
    const auto Jm = d.J.block(0, 6, Rows, nj);
    Eigen::Matrix<double, Rows, Rows> A;
    A.noalias() = Jm * Jm.transpose();
    A.diagonal().array() += o.damping * o.damping;
    const Eigen::Matrix<double, Rows, 1> y = A.ldlt().solve(e);
    d.dtheta.noalias() = Jm.transpose() * y;
    const double m = d.dtheta.cwiseAbs().maxCoeff();
    if (m > o.max_step_rad) d.dtheta *= o.max_step_rad / m;
    s.theta_rad += d.dtheta;
    s.theta_rad = s.theta_rad.cwiseMax(model.jointLowerLimits_rad()).cwiseMin(model.jointUpperLimits_rad());
  }
}

}  // namespace

IkResult inverseKinematicsPosition(const Model& model, Data& d, State& s, const PointRef& pt,
                                   const Eigen::Vector3d& p_target_I, const IkOptions& o) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p_target_I;
  return solve<3>(model, d, s, pt, X, o);
}

IkResult inverseKinematicsPose(const Model& model, Data& d, State& s, const PointRef& pt,
                               const Eigen::Isometry3d& X_target_I, const IkOptions& o) {
  return solve<6>(model, d, s, pt, X_target_I, o);
}

}  // namespace grapple::model

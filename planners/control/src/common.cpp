#include <cmath>
#include <fmt/format.h>

#include "grapple/control/types.hpp"

namespace grapple::control {

const char* toString(ControlStatus status) {
  switch (status) {
    case ControlStatus::kOk: return "ok";
    case ControlStatus::kSingularInertia: return "singular inertia";
    case ControlStatus::kSingularJacobian: return "singular jacobian";
  }
  return "unknown";
}

void checkState(const model::Model& model, const model::State& s, const char* where) {
  if (s.theta_rad.size() != model.nj() || s.theta_dot_rad_s.size() != model.nj())
    throw ControlError(fmt::format(
        "{}: state has {} joint angles and {} joint rates, model '{}' has {} joints", where,
        s.theta_rad.size(), s.theta_dot_rad_s.size(), model.name(), model.nj()));
  const auto bad = [&](const char* field) {
    throw ControlError(fmt::format("{}: state.{} is not finite", where, field));
  };
  if (!s.p_B_I.allFinite()) bad("p_B_I");
  if (!s.q_IB.coeffs().allFinite()) bad("q_IB");
  if (!s.v_B_I.allFinite()) bad("v_B_I");
  if (!s.w_B_I.allFinite()) bad("w_B_I");
  if (!s.theta_rad.allFinite()) bad("theta_rad");
  if (!s.theta_dot_rad_s.allFinite()) bad("theta_dot_rad_s");
  if (std::abs(s.q_IB.norm() - 1.0) > 1e-6)
    throw ControlError(
        fmt::format("{}: state.q_IB has norm {} (must be a unit quaternion)", where, s.q_IB.norm()));
}

void checkGains(const Gains& g, const char* where, const char* name) {
  if (!(std::isfinite(g.kd_per_s) && g.kd_per_s >= 0.0))
    throw ControlError(fmt::format("{}: {}.kd_per_s = {} (must be finite and >= 0)", where, name,
                                   g.kd_per_s));
  if (!(std::isfinite(g.kp_per_s2) && g.kp_per_s2 >= 0.0))
    throw ControlError(fmt::format("{}: {}.kp_per_s2 = {} (must be finite and >= 0)", where, name,
                                   g.kp_per_s2));
}

Eigen::Vector3d quaternionErrorVector(const Eigen::Quaterniond& q_d, const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond dq = q_d.normalized() * q.normalized().conjugate();  // eq. 44
  return dq.w() < 0.0 ? Eigen::Vector3d(-dq.vec()) : Eigen::Vector3d(dq.vec());
}

}  // namespace grapple::control

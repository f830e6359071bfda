#include "grapple/mission/joint_plan.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "grapple/capture/path.hpp"

namespace grapple::mission {
namespace {
std::string firstBad(const std::vector<double>& v, const char* name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return fmt::format("{}[{}] is {}", name, i, v[i]);
  return "";
}
}  // namespace

std::string checkCapturePlan(const CapturePlan& p, int nj) {
  const std::size_t N = p.t_s.size(), n = static_cast<std::size_t>(std::max(nj, 0));
  if (p.joint_count != nj) return fmt::format("joint_count {}, the robot has {} joints", p.joint_count, nj);
  if (N < 2) return fmt::format("{} samples (need at least 2)", N);
  if (p.q_rad.size() != N * n || p.qd_rad_s.size() != N * n || p.qdd_rad_s2.size() != N * n)
    return fmt::format("q/qd/qdd have {}/{}/{} values, expected {} samples x {} joints", p.q_rad.size(),
                       p.qd_rad_s.size(), p.qdd_rad_s2.size(), N, n);
  for (const std::string& s : {firstBad(p.t_s, "t_s"), firstBad(p.q_rad, "q_rad"), firstBad(p.qd_rad_s, "qd_rad_s"),
                               firstBad(p.qdd_rad_s2, "qdd_rad_s2")})
    if (!s.empty()) return s;
  for (std::size_t i = 1; i < N; ++i)
    if (!(p.t_s[i] > p.t_s[i - 1])) return fmt::format("t_s not increasing at sample {}", i);
  return "";
}

std::string checkJointLimits(const CapturePlan& p, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                             const std::vector<std::string>& names) {
  constexpr double kSlackRad = 1e-9;
  const std::size_t n = static_cast<std::size_t>(p.joint_count);
  for (std::size_t i = 0; i < p.t_s.size(); ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double q = p.q_rad[i * n + j];
      const Eigen::Index k = static_cast<Eigen::Index>(j);
      if (q < lower[k] - kSlackRad || q > upper[k] + kSlackRad)
        return fmt::format("sample {} (t = {:.3f} s): joint '{}' at {:.6g} rad, outside its limits [{:.6g}, {:.6g}] rad", i,
                           p.t_s[i], j < names.size() ? names[j] : std::to_string(j), q, lower[k], upper[k]);
    }
  return "";
}

JointPlan::JointPlan(const CapturePlan& p)
    : id_(p.plan_id), nj_(p.joint_count), t_(p.t_s), q_(p.q_rad), qd_(p.qd_rad_s), qdd_(p.qdd_rad_s2) {
  const std::size_t want = t_.size() * static_cast<std::size_t>(std::max(nj_, 0));
  if (nj_ <= 0 || t_.size() < 2 || q_.size() != want || qd_.size() != want || qdd_.size() != want)
    throw std::invalid_argument("capture plan " + std::to_string(id_) + ": " + std::to_string(t_.size()) +
                                " samples with q/qd/qdd of " + std::to_string(q_.size()) + "/" +
                                std::to_string(qd_.size()) + "/" + std::to_string(qdd_.size()) + " values for " +
                                std::to_string(nj_) + " joints");
}

void JointPlan::sample(double t, control::JointReference& ref) const {
  const std::size_t n = static_cast<std::size_t>(nj_);
  const std::size_t N = t_.size();
  if (t >= t_.back()) {  // held at the last angles, at rest
    for (std::size_t j = 0; j < n; ++j) {
      ref.theta_rad[static_cast<Eigen::Index>(j)] = q_[(N - 1) * n + j];
      ref.theta_dot_rad_s[static_cast<Eigen::Index>(j)] = 0.0;
      ref.theta_ddot_rad_s2[static_cast<Eigen::Index>(j)] = 0.0;
    }
    return;
  }
  const double tc = std::max(t, t_.front());
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), tc) - t_.begin()) - 1;
  const double T = t_[i + 1] - t_[i];
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t a = i * n + j, b = (i + 1) * n + j;
    const capture::Quintic qn = capture::Quintic::make(q_[a], qd_[a], qdd_[a], q_[b], qd_[b], qdd_[b], T);
    double x, v, acc;
    qn.eval(tc - t_[i], x, v, acc);
    ref.theta_rad[static_cast<Eigen::Index>(j)] = x;
    ref.theta_dot_rad_s[static_cast<Eigen::Index>(j)] = v;
    ref.theta_ddot_rad_s2[static_cast<Eigen::Index>(j)] = acc;
  }
}

}  // namespace grapple::mission

// The capture plan's joint trajectory, quintic Hermite between its samples (q, qd, qdd match the
// plan at every sample). Before the first sample: the first; after the last: held at the last
// angles, at rest.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "grapple/control/joint_tracking.hpp"
#include "grapple/mission/inputs.hpp"

namespace grapple::mission {

// "" if the plan is usable for nj joints (at least 2 samples, sizes N*nj, times increasing,
// every value finite), else why, naming the field and index ("t_s not increasing at sample 4").
std::string checkCapturePlan(const CapturePlan& p, int nj);
// "" if every sample of a well-formed plan keeps every joint within [lower, upper] (1e-9 rad of
// slack), else the first one outside, naming the sample, its time, the joint and its limits.
std::string checkJointLimits(const CapturePlan& p, const Eigen::VectorXd& lower_rad, const Eigen::VectorXd& upper_rad,
                             const std::vector<std::string>& joint_names);

class JointPlan {
 public:
  JointPlan() = default;
  // A plan that passed checkCapturePlan; throws std::invalid_argument on mismatched sizes or
  // fewer than 2 samples.
  explicit JointPlan(const CapturePlan& p);
  // [no alloc]: ref sized nj.
  void sample(double t_s, control::JointReference& ref) const;
  double endTime() const { return t_.empty() ? 0.0 : t_.back(); }
  std::uint64_t id() const { return id_; }

 private:
  std::uint64_t id_ = 0;
  int nj_ = 0;
  std::vector<double> t_, q_, qd_, qdd_;
};

}  // namespace grapple::mission

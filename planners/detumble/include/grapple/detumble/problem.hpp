#pragma once
// Options, problem and result of the detumble planner, kept apart (style.md 8).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "grapple/detumble/bezier_path.hpp"

namespace grapple::detumble {

// Bad user input (an option or problem field out of range); the message names field and value.
class DetumbleError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// What to do with the velocity component that pushed a particle out of the box (eq. 31).
enum class BoundaryVelocity { kZero, kReverse };

// PSO settings (eq. 28-31, defaults eq. 50) and the sampling of the torque constraint.
struct PsoOptions {
  int particles = 10;
  int iterations = 100;
  double c1 = 1.496;
  double c2 = 1.496;
  double w_max = 0.7298;  // inertia weight at the first iteration (eq. 29)
  double w_min = 0.4;     // ... and at the last
  std::uint64_t seed = 1;
  BoundaryVelocity boundary_velocity = BoundaryVelocity::kZero;
  // Initial velocities uniform in +-fraction * (box width); not given by the paper.
  double initial_velocity_fraction = 0.1;
  // Particle 0 starts at decoupledWarmStart (detumble.hpp), clamped into the box, instead of
  // a random point; the rest of the swarm is random as in the paper. Not the paper's (it
  // does not say how it initializes).
  bool warm_start = true;
  // ... and its initial velocity uniform in +-fraction * (box width), small so that it refines
  // around the warm start while the random particles explore.
  double warm_start_velocity_fraction = 1e-3;
  // Degree m > 4: every other particle starts with zero inner offsets (a quartic path).
  bool start_on_quartic = true;
  // Samples of s in [0, 1] (even, >= 8) on which the torque limit is imposed during the search;
  // the best plan is then re-searched on final_sample_factor times as many samples and
  // certified between samples (checkTorque) inside its margin window, T widened if needed.
  // 0: automatic, max(32, 8 m) (higher degrees put narrower peaks between samples; 16 for the
  // quartic made the search slower and noisier, not faster).
  int constraint_samples = 0;
  int final_sample_factor = 8;
  // The search imposes (1 - margin) x limit on its samples: the optimizer places torque peaks
  // between samples (the error is O(h^2)), and the fine re-search and the certification with
  // the full limit then still find the plan admissible near the searched T.
  double constraint_margin = 5e-3;
  // A duration T counts as admissible only if every T' in [T, (1 + margin) T] is (on the
  // samples): the torque is not monotone in T, and without a window the optimizer drives the
  // plan into admissible islands of vanishing width that no controller could hold.
  double duration_margin = 1e-3;
  // Certification of the final plan: coarse intervals and maximum bisection depth.
  int certify_intervals = 64;
  int certify_max_depth = 18;
  // Skip work that cannot change the swarm (eq. 28 only compares a value with the particle's
  // best): stop the duration search of a design whose cost bound already reaches that best, and
  // call the workspace hook only for values below it. Same result either way (tests compare);
  // off: every design fully evaluated and checked.
  bool prune = true;
  // Admissible durations [s].
  double duration_min_s = 1e-3;
  double duration_max_s = 1e4;
};

// Returns true when the whole path is reachable by the arm within its joint limits (eq. 27).
// Filled by the caller (inverse kinematics lives in sim/model); empty means no check.
using WorkspaceCheck = std::function<bool(const BezierPath&)>;

// The planning problem at the capture instant (detumble.md §2).
struct DetumbleProblem {
  Eigen::Vector3d phi_start_rad = Eigen::Vector3d::Zero();           // Z-Y-X Euler angles
  Eigen::Vector3d phi_dot_start_rad_s = Eigen::Vector3d::Zero();     // Euler-angle rates
  Eigen::Matrix3d inertia_B_kgm2 = Eigen::Matrix3d::Identity();      // estimated, target frame
  Eigen::Vector3d torque_limit_Nm = Eigen::Vector3d::Constant(0.6);  // per target axis (eq. 21)
  // Search box of the final attitude phi_f (eq. 24).
  Eigen::Vector3d phi_f_lower_rad = Eigen::Vector3d::Constant(-0.5);
  Eigen::Vector3d phi_f_upper_rad = Eigen::Vector3d::Constant(0.5);
  // For degree m > 4: the free inner points P_2..P_(m-3) are searched as offsets from the
  // degree-elevated quartic through the same phi_f, within +-inner_offset_max_rad per angle
  // (offset zero reproduces the quartic path exactly).
  Eigen::Vector3d inner_offset_max_rad = Eigen::Vector3d::Constant(0.1);
  double weight_time = 1.0;    // w1 of eq. 23 [1/s]
  double weight_effort = 0.0;  // w2 of eq. 23 [1/(N^2 m^2 s)]
  int degree = 4;              // m, kMinDegree..kMaxDegree
  WorkspaceCheck workspace_ok;
};

enum class DetumbleStatus {
  kSolved,               // an admissible, certified plan
  kNoAdmissiblePath,     // no particle found an admissible duration inside the workspace
  kCertificationFailed,  // the torque bound could not be certified between samples
  kWorkspaceViolation,   // the certified (slightly longer) final path left the workspace
};

const char* toString(DetumbleStatus status);

struct DetumbleResult {
  DetumbleStatus status = DetumbleStatus::kNoAdmissiblePath;
  BezierPath path;  // control points, T, degree
  Eigen::Vector3d phi_f_rad = Eigen::Vector3d::Zero();
  double cost = 0.0;            // Gamma (eq. 23) of the returned path
  int iterations = 0;           // PSO iterations run
  int converged_iteration = 0;  // first iteration whose best cost is within 1e-6 rel. of final
  std::vector<double>
      best_cost_history;  // best cost after the initial swarm (0) and each iteration
  Eigen::Vector3d max_abs_torque_Nm = Eigen::Vector3d::Zero();  // largest sampled |tau_B,i|
  Eigen::Vector3d torque_bound_Nm = Eigen::Vector3d::Zero();    // certified upper bound
  double search_duration_s = 0.0;  // T on the sampled constraint, before certification
  // Evaluations whose trig fixed point did not converge (T: shortest self-consistent iterate).
  int duration_search_failures = 0;
  double solve_time_s = 0.0;
};

}  // namespace grapple::detumble

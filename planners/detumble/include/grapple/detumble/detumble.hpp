#pragma once
// The detumble planner (detumble.md §2-3): for a final attitude phi_f (and, for degree m > 4,
// offsets of the inner control points) the shortest admissible duration T; PSO over them
// minimizing Gamma = w1 T + w2 int_0^T tau^T tau dt (eq. 23).
//
// Shortest admissible T. For a fixed design the peak torque is NOT monotone in T: for the
// quartic pure spin with phi_f fixed, the peak torque in units of I w0 / D (D = (alpha_f -
// alpha_s) / w0) is 6 x (1 - 2 D x) for k = 12 D x - 3 <= 1.5 (x = 1/T), which rises to 0.75 at
// T = 4D, falls to 0.5625 at T = 8D/3 and rises again below (tests check this); the quartic
// optimum of the 20 % case lies in such an island below a band of inadmissible T. Bisection
// would therefore find some boundary, not the shortest T. Instead: on the samples s_k = k/N the
// body-frame torque is an exact quadratic in x = 1/T once the trigonometric terms are frozen
// (only beta and gamma enter it, and they depend on T only through P_1 when the start rates of
// beta or gamma are non-zero). The admissible set of each sampled constraint is then a union of
// intervals with known ends, and the largest admissible x of their intersection (the global
// shortest T on the samples) is found by sweeping the constraints, lowering x to each one's
// largest admissible point until nothing changes. The trig terms are updated at the new T
// until that fixed point converges (one pass for a pure spin about z; secant-accelerated; when
// it does not converge, the shortest self-consistent iterate is taken and counted in
// DetumbleResult::duration_search_failures). Two safeguards (PsoOptions): the search imposes
// (1 - constraint_margin) x limit, and a T counts only if the whole window [T, (1 +
// duration_margin) T] is admissible (otherwise the optimizer finds islands of zero width).
//
// Final plan (solveDetumble): the best design is re-searched on final_sample_factor x more
// samples with the full limit, then certified between samples by checkTorque (Lipschitz bound,
// torque_check.hpp) inside its window; T is widened only if that fails.
//
// Objective: int tau^T tau dt by composite Simpson on the samples (exact for the search's own
// samples; O(h^4)). Cost reported in DetumbleResult is recomputed at the certified T on the
// fine samples.
#include <Eigen/Core>
#include <vector>

#include "grapple/detumble/bezier_path.hpp"
#include "grapple/detumble/problem.hpp"

namespace grapple::detumble {

// Number of PSO design variables: phi_f (3) and 3 (m - 4) inner-point offsets.
int designSize(int degree);

// Samples of the search's torque constraint: options.constraint_samples, or max(32, 8 m) for 0.
int resolvedSamples(const PsoOptions& options, int degree);

// Throws DetumbleError naming the field and its value when the problem or options are invalid.
void validate(const DetumbleProblem& problem, const PsoOptions& options);

// Lower and upper corners of the search box (eq. 24) in design space.
void designBox(const DetumbleProblem& problem, Eigen::Ref<Eigen::VectorXd> lower,
               Eigen::Ref<Eigen::VectorXd> upper);

// Control points (eq. 18, generalized to degree m): P_0 = phi_s, P_1 = phi_s + (T/m) phi_dot_s,
// P_(m-2) = P_(m-1) = P_m = phi_f, inner P_j = (degree-elevated quartic)_j + offset_j.
BezierPath makePath(const DetumbleProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& design,
                    double duration_s);

struct DurationSearch {
  bool ok = false;          // an admissible T exists within [duration_min_s, duration_max_s]
  double duration_s = 0.0;  // shortest admissible T on the sampled constraint
  double effort = 0.0;      // int_0^T tau^T tau dt [N^2 m^2 s], composite Simpson on the samples
  int fixed_point_iterations = 0;
};

// Shortest admissible T for one design (allocates its tables; the PSO reuses its own).
DurationSearch shortestDuration(const DetumbleProblem& problem, const PsoOptions& options,
                                const Eigen::Ref<const Eigen::VectorXd>& design);

// Warm start of the PSO: the time-optimal path when each Euler angle is treated as a decoupled
// double integrator (torque_i = I_i phi_ddot_i), the gyroscopic and tilt couplings ignored.
// Per angle, with d = (T/m) phi_dot_s and P_j = phi_s + u_j d (u_0 = 0, u_1 = 1 fixed by the
// start rate, u_(m-2) = u_(m-1) = u_m = kappa by the rest conditions), the second derivative in
// s is d g(s), g = m (m-1) sum_j Delta^2 u_j B_j^(m-2)(s), linear in the free u. The shape that
// minimizes peak = max_s |g| (a Chebyshev problem, solved once per degree) needs T = T_bb peak
// / m, T_bb = I |w| / tau_max the bang-bang time. Quartic in closed form: the peak of
// 12 (1-s) ((k-2) + (4-3k) s) is least, 12 * 4/9, at k = 5/3, so T = (4/3) T_bb
// (docs/detumble.md). It is the optimum for a pure spin about a principal axis with the
// time-optimal weights and no tilt (the swarm then finds the tilt that shares torque across
// axes, and the trade-off of w2); otherwise only a starting point.
struct DecoupledShape {
  int degree = 4;
  std::vector<double> u;  // u_0 .. u_m
  double peak = 0.0;      // max_s |g(s)|
};
// Computed once per degree and cached (thread-safe). Throws DetumbleError outside [4, 16].
const DecoupledShape& decoupledShape(int degree);

struct WarmStart {
  Eigen::VectorXd design;    // [phi_f; inner offsets], designSize(degree) entries
  double duration_s = 0.0;   // T the decoupled path needs, T_bb peak / m
  double bang_bang_s = 0.0;  // T_bb = max_i |h_B,i| / limit_i of the start body momentum
};
// The decoupled time-optimal design for the problem's start state, degree and limits, the same
// duration T for every angle (the slowest axis's): phi_f = phi_s + kappa (T/m) phi_dot_s.
WarmStart decoupledWarmStart(const DetumbleProblem& problem);
// The decoupled quartic that minimizes the problem's own Gamma = w1 T + w2 int tau^T tau dt
// (the same approximation, one kappa for all angles, inner offsets zero for m > 4): for w2 > 0
// the swarm's second starting point.
WarmStart decoupledQuarticTradeoff(const DetumbleProblem& problem);

// Eq. 31: clamps x into [lower, upper]; each velocity component that pushed its coordinate out
// is zeroed or reversed.
void clampToBox(Eigen::Ref<Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> v,
                const Eigen::Ref<const Eigen::VectorXd>& lower,
                const Eigen::Ref<const Eigen::VectorXd>& upper, BoundaryVelocity mode);

// Runs the PSO and certifies the best plan. Deterministic for a given seed. Throws DetumbleError
// on invalid input; a failed search is a status, never an exception.
DetumbleResult solveDetumble(const DetumbleProblem& problem, const PsoOptions& options);

}  // namespace grapple::detumble

// PSO of detumble.md §3 (eq. 28-31) over the final attitude (and inner control points), and the
// certification of the best plan.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "evaluator.hpp"
#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/torque_check.hpp"

namespace grapple::detumble {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kWarmStartSlack = 0.01;

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

[[noreturn]] void fail(const std::string& what) { throw DetumbleError("detumble: " + what); }

bool finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

// Portable uniform [0, 1): the top 53 bits of std::mt19937_64, whose sequence the standard fixes
// (std::uniform_real_distribution is implementation-defined).
struct Uniform {
  std::mt19937_64 engine;
  explicit Uniform(std::uint64_t seed) : engine(seed) {}
  double operator()() { return double(engine() >> 11) * 0x1.0p-53; }
};

}  // namespace

const char* toString(DetumbleStatus status) {
  switch (status) {
    case DetumbleStatus::kSolved:
      return "solved";
    case DetumbleStatus::kNoAdmissiblePath:
      return "no_admissible_path";
    case DetumbleStatus::kCertificationFailed:
      return "certification_failed";
    case DetumbleStatus::kWorkspaceViolation:
      return "workspace_violation";
  }
  return "unknown";
}

void validate(const DetumbleProblem& p, const PsoOptions& o) {
  if (!(p.degree >= kMinDegree && p.degree <= kMaxDegree))
    fail("problem.degree = " + std::to_string(p.degree) + " outside [4, 16]");
  if (!(p.phi_start_rad.allFinite() && p.phi_dot_start_rad_s.allFinite()))
    fail("problem start state is not finite");
  if (!(std::abs(p.phi_start_rad.y()) < 1.5))
    fail("problem.phi_start_rad beta = " + num(p.phi_start_rad.y()) + " too close to gimbal lock");
  if (!(finite(p.inertia_B_kgm2) && (p.inertia_B_kgm2 - p.inertia_B_kgm2.transpose()).norm() <=
                                        1e-12 * p.inertia_B_kgm2.norm()))
    fail("problem.inertia_B_kgm2 is not a finite symmetric matrix");
  if (!(Eigen::LLT<Eigen::Matrix3d>(p.inertia_B_kgm2).info() == Eigen::Success))
    fail("problem.inertia_B_kgm2 is not positive definite");
  for (int i = 0; i < 3; ++i) {
    if (!(p.torque_limit_Nm(i) > 0.0 && std::isfinite(p.torque_limit_Nm(i))))
      fail("problem.torque_limit_Nm[" + std::to_string(i) + "] = " + num(p.torque_limit_Nm(i)));
    if (!(p.phi_f_lower_rad(i) <= p.phi_f_upper_rad(i) && std::isfinite(p.phi_f_lower_rad(i)) &&
          std::isfinite(p.phi_f_upper_rad(i))))
      fail("problem.phi_f box axis " + std::to_string(i) + " = [" + num(p.phi_f_lower_rad(i)) +
           ", " + num(p.phi_f_upper_rad(i)) + "]");
    if (!(p.inner_offset_max_rad(i) >= 0.0 && std::isfinite(p.inner_offset_max_rad(i))))
      fail("problem.inner_offset_max_rad[" + std::to_string(i) +
           "] = " + num(p.inner_offset_max_rad(i)));
  }
  if (!(p.weight_time >= 0.0 && p.weight_effort >= 0.0 && p.weight_time + p.weight_effort > 0.0 &&
        std::isfinite(p.weight_time) && std::isfinite(p.weight_effort)))
    fail("problem weights (" + num(p.weight_time) + ", " + num(p.weight_effort) +
         ") must be >= 0 and not both 0");
  if (!(o.particles >= 1)) fail("options.particles = " + std::to_string(o.particles));
  if (!(o.iterations >= 1)) fail("options.iterations = " + std::to_string(o.iterations));
  if (!(o.c1 >= 0.0 && o.c2 >= 0.0)) fail("options.c1/c2 = " + num(o.c1) + "/" + num(o.c2));
  if (!(o.w_max >= 0.0 && o.w_min >= 0.0))
    fail("options.w_max/w_min = " + num(o.w_max) + "/" + num(o.w_min));
  if (!(o.initial_velocity_fraction >= 0.0))
    fail("options.initial_velocity_fraction = " + num(o.initial_velocity_fraction));
  if (!(o.warm_start_velocity_fraction >= 0.0))
    fail("options.warm_start_velocity_fraction = " + num(o.warm_start_velocity_fraction));
  if (!(o.constraint_samples == 0 || (o.constraint_samples >= 8 && o.constraint_samples % 2 == 0)))
    fail("options.constraint_samples = " + std::to_string(o.constraint_samples) +
         " (0 for automatic, or even and >= 8)");
  if (!(o.final_sample_factor >= 1 &&
        o.final_sample_factor * resolvedSamples(o, p.degree) <= 65536))
    fail("options.final_sample_factor = " + std::to_string(o.final_sample_factor));
  if (!(o.constraint_margin >= 0.0 && o.constraint_margin < 0.5))
    fail("options.constraint_margin = " + num(o.constraint_margin));
  if (!(o.duration_margin >= 0.0 && o.duration_margin < 1.0))
    fail("options.duration_margin = " + num(o.duration_margin));
  if (!(o.certify_intervals >= 1 && o.certify_max_depth >= 0 && o.certify_max_depth <= 40))
    fail("options.certify_intervals/max_depth = " + std::to_string(o.certify_intervals) + "/" +
         std::to_string(o.certify_max_depth));
  if (!(o.duration_min_s > 0.0 && o.duration_max_s > o.duration_min_s))
    fail("options.duration range [" + num(o.duration_min_s) + ", " + num(o.duration_max_s) + "]");
}

void clampToBox(Eigen::Ref<Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> v,
                const Eigen::Ref<const Eigen::VectorXd>& lower,
                const Eigen::Ref<const Eigen::VectorXd>& upper, BoundaryVelocity mode) {
  for (Eigen::Index d = 0; d < x.size(); ++d) {
    const bool below = x(d)<lower(d), above = x(d)> upper(d);
    if (!below && !above) continue;
    x(d) = below ? lower(d) : upper(d);  // eq. 31
    v(d) = mode == BoundaryVelocity::kZero ? 0.0 : -v(d);
  }
}

namespace {

// The swarm of eq. 28 and its bests (everything the loop touches, allocated once: style.md 1).
struct Swarm {
  Swarm(int D, int P) : X(D, P), V(D, P), Xp(D, P), Jp(Eigen::VectorXd::Constant(P, kInf)), Tp(Eigen::VectorXd::Zero(P)), xg(D) {}
  Eigen::MatrixXd X, V, Xp;  // positions, velocities, personal bests (one column per particle)
  Eigen::VectorXd Jp, Tp;    // personal best cost and its duration
  Eigen::VectorXd xg;        // global best
  double Jg = kInf, Tg = 0.0;
};

// Gamma of eq. 23 for column p of X, or +inf when no admissible path exists. cutoff: the
// particle's best so far. Eq. 28 only compares the value with it, so a design that provably
// cannot beat it (Evaluator::search's bound) may return +inf, and the workspace hook (the
// expensive part with inverse kinematics) runs only for a value below it: same swarm, same
// result, fewer evaluations.
class Fitness {
 public:
  Fitness(const DetumbleProblem& problem, const PsoOptions& options, DetumbleResult& result)
      : problem_(problem), options_(options), result_(result), ev_(problem, options),
        check_workspace_(static_cast<bool>(problem.workspace_ok)) {
    candidate_.degree = problem.degree;
  }
  int designSize() const { return ev_.designSize(); }
  double operator()(const double* design, double& T, double cutoff) {
    ev_.setDesign(design);
    double effort = 0.0;
    int fp_iters = 0;
    bool abandoned = false;
    if (!options_.prune) cutoff = kInf;
    const bool ok = ev_.search(T, effort, fp_iters, cutoff, &abandoned);
    if (abandoned) return kInf;
    if (fp_iters > 12) ++result_.duration_search_failures;  // no fixed point (see search)
    if (!ok) return kInf;
    const double J = problem_.weight_time * T + problem_.weight_effort * effort;
    if (check_workspace_ && J < cutoff) {
      candidate_.duration_s = T;
      ev_.controlPoints(T, candidate_.control_points);
      if (!problem_.workspace_ok(candidate_)) return kInf;
    }
    return J;
  }

 private:
  const DetumbleProblem& problem_;
  const PsoOptions& options_;
  DetumbleResult& result_;
  detail::Evaluator ev_;
  BezierPath candidate_;
  bool check_workspace_;
};

// Initial positions and velocities, uniform in the box; then half the swarm on quartic paths
// and the warm starts (options), each clamped into the box.
void seedSwarm(const DetumbleProblem& problem, const PsoOptions& options, const Eigen::VectorXd& lower,
               const Eigen::VectorXd& upper, Uniform& uniform, Swarm& s) {
  const Eigen::Index D = s.X.rows(), P = s.X.cols();
  const Eigen::VectorXd width = upper - lower;
  for (Eigen::Index p = 0; p < P; ++p)
    for (Eigen::Index d = 0; d < D; ++d) {
      s.X(d, p) = lower(d) + uniform() * width(d);
      s.V(d, p) = (2.0 * uniform() - 1.0) * options.initial_velocity_fraction * width(d);
    }
  // For m > 4 half of the swarm starts with zero inner offsets, i.e. on quartic paths (the
  // degree-m space contains them), so the search does not start worse than the quartic's.
  if (options.start_on_quartic)
    for (Eigen::Index p = 0; p < P; p += 2) s.X.block(3, p, D - 3, 1).setZero();
  if (!options.warm_start) return;
  // For limits a little below the search's own ((1 - margin) x limit): the design's inner
  // offsets are fixed in radians while P_1 moves with T, so a path exactly at the limit at one T
  // need not be admissible near it; 1 % of slack keeps it inside the search's window.
  DetumbleProblem tighter = problem;
  tighter.torque_limit_Nm *= (1.0 - options.constraint_margin) * (1.0 - kWarmStartSlack);
  s.X.col(0) = decoupledWarmStart(tighter).design;
  int warm = 1;
  // With an effort weight the optimum is a slower path: the decoupled trade-off quartic.
  if (P >= 2 && problem.weight_effort > 0.0 && problem.weight_time > 0.0)
    s.X.col(warm++) = decoupledQuarticTradeoff(tighter).design;
  // Warm particles explore locally: their initial velocities are a small fraction of the box
  // (a velocity of zero would leave them where they are, since p_best = g_best = x).
  Eigen::VectorXd v(D);
  for (int p = 0; p < warm; ++p) {
    for (Eigen::Index d = 0; d < D; ++d) s.V(d, p) = (2.0 * uniform() - 1.0) * options.warm_start_velocity_fraction * width(d);
    v = s.V.col(p);
    clampToBox(s.X.col(p), v, lower, upper, BoundaryVelocity::kZero);
  }
}

// The first evaluation: every particle's best is where it starts.
void evaluateSeeds(Fitness& fitness, Swarm& s) {
  s.xg = s.X.col(0);
  for (Eigen::Index p = 0; p < s.X.cols(); ++p) {
    double T = 0.0;
    const double J = fitness(s.X.col(p).data(), T, kInf);
    s.Xp.col(p) = s.X.col(p);
    s.Jp(p) = J;
    s.Tp(p) = T;
    if (J < s.Jg) {
      s.Jg = J;
      s.Tg = T;
      s.xg = s.X.col(p);
    }
  }
}

// One sweep of eq. 28 at inertia weight w, then the synchronous global best (the order of the
// particles within a sweep does not matter).
void sweep(const PsoOptions& options, double w, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
           Uniform& uniform, Fitness& fitness, Swarm& s) {
  const Eigen::Index D = s.X.rows(), P = s.X.cols();
  for (Eigen::Index p = 0; p < P; ++p) {
    for (Eigen::Index d = 0; d < D; ++d) {
      const double r1 = uniform(), r2 = uniform();
      // Eq. 28.
      s.V(d, p) = w * s.V(d, p) + options.c1 * r1 * (s.Xp(d, p) - s.X(d, p)) + options.c2 * r2 * (s.xg(d) - s.X(d, p));
      s.X(d, p) += s.V(d, p);
    }
    clampToBox(s.X.col(p), s.V.col(p), lower, upper, options.boundary_velocity);
    double T = 0.0;
    const double J = fitness(s.X.col(p).data(), T, s.Jp(p));
    if (J < s.Jp(p)) {
      s.Jp(p) = J;
      s.Tp(p) = T;
      s.Xp.col(p) = s.X.col(p);
    }
  }
  for (Eigen::Index p = 0; p < P; ++p)
    if (s.Jp(p) < s.Jg) {
      s.Jg = s.Jp(p);
      s.Tg = s.Tp(p);
      s.xg = s.Xp.col(p);
    }
}

// Certify the best plan between samples (torque_check.hpp). The coarse samples may miss a peak
// between them, so re-search T on a finer grid first, then certify inside the margin window; as
// a last resort widen T until the bound holds. Fills the path, its torque figures, the cost and
// the status.
void certifyBest(const DetumbleProblem& problem, const PsoOptions& options, const Swarm& s, DetumbleResult& result) {
  result.search_duration_s = s.Tg;
  PsoOptions fine_options = options;
  fine_options.constraint_samples = resolvedSamples(options, problem.degree) * options.final_sample_factor;
  fine_options.constraint_margin = 0.0;  // the full limit from here on
  detail::Evaluator fine(problem, fine_options);
  fine.setDesign(s.xg.data());
  const auto check = [&](double T) {
    result.path.duration_s = T;
    fine.controlPoints(T, result.path.control_points);
    return checkTorque(result.path, problem.inertia_B_kgm2, problem.torque_limit_Nm, options.certify_intervals,
                       options.certify_max_depth);
  };
  double T_fine = s.Tg, effort_fine = 0.0;
  int fp_iters = 0;
  // With the full limit the design's admissible set only grows, so T_fine <= Tg unless the
  // coarse samples missed more than the margin; then stay with the searched T.
  if (!fine.search(T_fine, effort_fine, fp_iters) || T_fine > s.Tg) T_fine = s.Tg;
  TorqueCheck tc;
  double T_ok = T_fine;
  bool found = false;
  // The ladder starts 1e-4 above the fine search's T: at its T the sampled peak is exactly at
  // the limit, so the Lipschitz bisection needs thousands of samples near the peak to certify
  // (or fails) there, hundreds at 1e-4 (0.2 ms on a 2 s plan).
  for (const double f : {1e-4, 0.3, 0.999}) {
    // f: 1e-4 is an absolute relative step, the others fractions of the margin window.
    const double delta = f < 1e-3 ? f : f * options.duration_margin;
    T_ok = T_fine * (1.0 + delta);
    tc = check(T_ok);
    if (tc.certified) {
      found = true;
      break;
    }
  }
  if (!found) {
    double T_bad = T_ok, delta = 2.0 * options.duration_margin + 1e-4;
    for (int k = 0; k < 40 && !found; ++k, delta *= 2.0) {
      const double T = T_fine * (1.0 + delta);
      if (T > options.duration_max_s) break;
      tc = check(T);
      if (tc.certified) {
        T_ok = T;
        found = true;
      } else {
        T_bad = T;
      }
    }
    if (found) {
      for (int k = 0; k < 8; ++k) {
        const double T = 0.5 * (T_bad + T_ok);
        if (check(T).certified)
          T_ok = T;
        else
          T_bad = T;
      }
      tc = check(T_ok);
    }
  }
  result.path.duration_s = T_ok;
  fine.controlPoints(T_ok, result.path.control_points);
  result.max_abs_torque_Nm = tc.max_sampled_Nm;
  result.torque_bound_Nm = tc.upper_bound_Nm;
  result.cost = problem.weight_time * T_ok + problem.weight_effort * fine.effortAt(T_ok);
  if (!tc.certified) {
    result.status = DetumbleStatus::kCertificationFailed;
  } else if (problem.workspace_ok && T_ok != s.Tg && !problem.workspace_ok(result.path)) {
    result.status = DetumbleStatus::kWorkspaceViolation;
  } else {
    result.status = DetumbleStatus::kSolved;
  }
}

}  // namespace

DetumbleResult solveDetumble(const DetumbleProblem& problem, const PsoOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  validate(problem, options);
  DetumbleResult result;
  Fitness fitness(problem, options, result);
  const int D = fitness.designSize(), P = options.particles, iters = options.iterations;
  Eigen::VectorXd lower(D), upper(D);
  designBox(problem, lower, upper);
  Swarm swarm(D, P);
  result.best_cost_history.assign(iters + 1, kInf);

  Uniform uniform(options.seed);
  seedSwarm(problem, options, lower, upper, uniform, swarm);
  evaluateSeeds(fitness, swarm);
  result.best_cost_history[0] = swarm.Jg;
  for (int it = 1; it <= iters; ++it) {
    // Eq. 29: inertia weight decreasing linearly from w_max (first) to w_min (last iteration).
    const double w = iters == 1 ? options.w_max
                                : options.w_max - (options.w_max - options.w_min) * double(it - 1) / double(iters - 1);
    sweep(options, w, lower, upper, uniform, fitness, swarm);
    result.best_cost_history[it] = swarm.Jg;
  }
  result.iterations = iters;
  result.converged_iteration = iters;
  for (int it = 0; it <= iters; ++it)
    if (std::abs(result.best_cost_history[it] - swarm.Jg) <= 1e-6 * std::abs(swarm.Jg)) {
      result.converged_iteration = it;
      break;
    }
  result.phi_f_rad = swarm.xg.head<3>();
  result.path.degree = problem.degree;
  if (!std::isfinite(swarm.Jg)) {
    result.status = DetumbleStatus::kNoAdmissiblePath;
    result.cost = swarm.Jg;
  } else {
    certifyBest(problem, options, swarm, result);
  }
  result.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace grapple::detumble

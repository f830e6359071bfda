// Convergence study of the detumble PSO (issue 6: "best cost within 1e-6 relative of the final
// in at most 40 iterations on the 20 % case"). Prints, per seed, converged_iteration, T, cost and
// phi_f, then the spread of the final cost over the seeds. Not a test: numbers for docs/detumble.md.
//   grapple_detumble_convergence CASE W1 W2 [SAMPLES] [ALPHA_LO ALPHA_HI BG] [SEEDS]
// (environment: PSO_REVERSE=1 reverses the clamped velocity, PSO_V0=f initial velocity fraction)
// ALPHA_LO/HI: box of alpha_f relative to alpha_s; BG: +- box of beta_f, gamma_f relative to phi_s.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/paper_cases.hpp"

namespace gd = grapple::detumble;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s CASE W1 W2 [SAMPLES] [ALPHA_LO ALPHA_HI BG] [SEEDS]\n", argv[0]);
    return 2;
  }
  gd::DetumbleProblem p = gd::paperCase(argv[1]);
  p.weight_time = std::atof(argv[2]);
  p.weight_effort = std::atof(argv[3]);
  gd::PsoOptions o;
  if (argc > 4) o.constraint_samples = std::atoi(argv[4]);
  if (argc > 7) {
    const double lo = std::atof(argv[5]), hi = std::atof(argv[6]), bg = std::atof(argv[7]);
    p.phi_f_lower_rad = p.phi_start_rad + Eigen::Vector3d(lo, -bg, -bg);
    p.phi_f_upper_rad = p.phi_start_rad + Eigen::Vector3d(hi, bg, bg);
  }
  const int seeds = argc > 8 ? std::atoi(argv[8]) : 10;
  // Optional knobs that are ours, not the paper's (eq. 31 mode, initial velocity).
  if (const char* v = std::getenv("PSO_REVERSE")) o.boundary_velocity = gd::BoundaryVelocity::kReverse, (void)v;
  if (const char* v = std::getenv("PSO_V0")) o.initial_velocity_fraction = std::atof(v);
  if (const char* a = std::getenv("PSO_WARM"); a && *a == '0') o.warm_start = false;
  std::vector<double> costs;
  std::vector<int> conv;
  for (int s = 1; s <= seeds; ++s) {
    o.seed = static_cast<std::uint64_t>(s);
    const gd::DetumbleResult r = gd::solveDetumble(p, o);
    std::printf("seed %2d  %-13s conv %3d  T %.9f  cost %.12f  phi_f (%.6f, %.6f, %.6f)\n", s,
                gd::toString(r.status), r.converged_iteration, r.path.duration_s, r.cost,
                r.phi_f_rad.x(), r.phi_f_rad.y(), r.phi_f_rad.z());
    costs.push_back(r.cost);
    conv.push_back(r.converged_iteration);
  }
  std::sort(conv.begin(), conv.end());
  const auto [mn, mx] = std::minmax_element(costs.begin(), costs.end());
  std::printf("converged_iteration min %d median %d max %d; cost spread %.3g relative\n",
              conv.front(), conv[conv.size() / 2], conv.back(), (*mx - *mn) / *mn);
  return 0;
}

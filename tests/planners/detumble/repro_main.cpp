// Prints the plans of a fixed set of solves (3 cases x degrees 4, 8 x weights x seeds), every
// number in hexadecimal floating point, for repro_test.cpp: built twice, once against
// grapple_detumble (its hot loops compiled for AVX2 and the baseline, the loader picks) and
// once from the same sources with GRAPPLE_NO_SIMD_CLONES (baseline only).
#include <cstdio>

#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/paper_cases.hpp"

namespace gd = grapple::detumble;

int main() {
  for (const char* name : {"20", "50", "heavy"})
    for (int m : {4, 8})
      for (double w2 : {0.0, 1.0})
        for (std::uint64_t seed : {1, 2}) {
          gd::DetumbleProblem p = gd::paperCase(name);
          p.degree = m;
          p.weight_effort = w2;
          gd::PsoOptions o;
          o.seed = seed;
          const gd::DetumbleResult r = gd::solveDetumble(p, o);
          std::printf("%s m=%d w2=%g seed=%d %s T=%a cost=%a conv=%d", name, m, w2, int(seed),
                      gd::toString(r.status), r.path.duration_s, r.cost, r.converged_iteration);
          for (int j = 0; j <= m; ++j)
            for (int i = 0; i < 3; ++i) std::printf(" %a", r.path.control_points(i, j));
          std::printf("\n");
        }
  return 0;
}

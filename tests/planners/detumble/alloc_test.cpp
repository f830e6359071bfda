// No heap allocation inside the PSO iteration loop: operator new is counted, and the workspace
// hook, called once per particle evaluation, marks the span from the first to the last
// evaluation of the loop. Own executable, since it replaces the global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/paper_cases.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace gd = grapple::detumble;

TEST(Allocation, NoneInsideThePsoLoop) {
  for (const char* name : {"20", "heavy"})
    for (int m : {4, 7}) {
      gd::DetumbleProblem p = gd::paperCase(name);
      p.degree = m;
      p.weight_effort = 1.0;
      gd::PsoOptions o;
      o.prune = false;  // the hook then marks every evaluation (pruning only skips work)
      const long loop_calls = long(o.particles) * (o.iterations + 1);
      long calls = 0, at_first = -1, at_last = -1;
      p.workspace_ok = [&](const gd::BezierPath&) {
        ++calls;
        if (calls == 1) at_first = g_allocations.load();
        if (calls == loop_calls) at_last = g_allocations.load();
        return true;
      };
      const gd::DetumbleResult r = gd::solveDetumble(p, o);
      ASSERT_EQ(r.status, gd::DetumbleStatus::kSolved);
      ASSERT_GE(calls, loop_calls);
      EXPECT_EQ(at_last - at_first, 0) << name << " m=" << m;
      EXPECT_GT(g_allocations.load(), 0);  // the counter does count (setup allocates)
    }
}

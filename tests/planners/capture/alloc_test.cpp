// The resolution loop does not allocate: malloc/calloc/realloc are interposed in this test
// binary (glibc; Eigen and operator new end there) and a run's allocations are counted for two
// plan lengths. Buffers sized once per run (histories, output) give the same count for any
// number of steps; an allocation inside the loop would scale with it.
#include <gtest/gtest.h>

#include <grapple/test_support/alloc_counter.hpp>

#include "grapple/capture/from_scenario.hpp"
#include "grapple/capture/planner.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::capture {
namespace {

long allocationsOfRun(Planner& planner, const Problem& p, double rho) {
  const long before = test_support::allocationCount();
  const RunResult r = planner.run(p, rho);
  const long after = test_support::allocationCount();
  EXPECT_EQ(r.status, Status::kOk) << r.message;
  return after - before;
}

TEST(Allocation, ResolutionLoopDoesNotAllocate) {
  for (const char* file : {"zhang3dof.yaml", "wang7dof-20.yaml"}) {
    const scenario::Scenario sc = scenario::loadScenario(std::string(GRAPPLE_SOURCE_DIR "/scenarios/") + file);
    for (const TaskMode task : {TaskMode::kPosition, TaskMode::kPose}) {
      Problem p = problemFromScenario(sc);
      p.task = task;
      Planner planner(p.model);
      for (double rho : {0.0, 0.5}) {
        Problem a = p, b = p;
        a.capture_time_s = 20.0;   // 2000 steps
        b.capture_time_s = 40.0;   // 4000 steps
        allocationsOfRun(planner, a, rho);  // warm-up: workspace buffers sized on first use
        const long na = allocationsOfRun(planner, a, rho);
        const long nb = allocationsOfRun(planner, b, rho);
        EXPECT_EQ(na, nb) << file << " task " << static_cast<int>(task) << " rho " << rho;
        EXPECT_GT(na, 0);  // the interposition works (histories and output are allocated)
      }
    }
  }
}

}  // namespace
}  // namespace grapple::capture

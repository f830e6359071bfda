// Capture planner speed (issue 5: the 180 s zhang3dof plan at 100 Hz, target < 50 ms).
// ZhangPlan is the whole plan: optimized and baseline runs, as grapple-analyze capture does.
#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include "grapple/capture/from_scenario.hpp"
#include "grapple/capture/planner.hpp"
#include "grapple/scenario/scenario.hpp"

namespace {

using namespace grapple;

const capture::Problem& problem(const char* file, capture::TaskMode task, double gain) {
  static std::map<std::string, capture::Problem> cache;
  const std::string key = std::string(file) + (task == capture::TaskMode::kPose ? "/pose" : "/pos") + std::to_string(gain);
  auto it = cache.find(key);
  if (it == cache.end()) {
    const scenario::Scenario sc = scenario::loadScenario(std::string(GRAPPLE_SOURCE_DIR "/scenarios/") + file);
    capture::Problem p = capture::problemFromScenario(sc);
    p.task = task;
    if (gain >= 0) p.gain_rho = gain;
    it = cache.emplace(key, p).first;
  }
  return it->second;
}

void ZhangPlan(benchmark::State& st) {
  const capture::Problem& p = problem("zhang3dof.yaml", capture::TaskMode::kPosition, -1);
  capture::Planner planner(p.model);  // rate 100 Hz (default)
  for (auto _ : st) {
    capture::PlanResult r = planner.plan(p);
    benchmark::DoNotOptimize(r.optimized.iem_kg);
  }
  st.counters["steps"] = 2 * 18000;
}
BENCHMARK(ZhangPlan)->Unit(benchmark::kMillisecond);

void ZhangOptimizedRun(benchmark::State& st) {
  const capture::Problem& p = problem("zhang3dof.yaml", capture::TaskMode::kPosition, -1);
  capture::Planner planner(p.model);
  for (auto _ : st) {
    capture::RunResult r = planner.run(p, p.gain_rho);
    benchmark::DoNotOptimize(r.iem_kg);
  }
}
BENCHMARK(ZhangOptimizedRun)->Unit(benchmark::kMillisecond);

void ZhangBaselineRun(benchmark::State& st) {
  const capture::Problem& p = problem("zhang3dof.yaml", capture::TaskMode::kPosition, -1);
  capture::Planner planner(p.model);
  for (auto _ : st) {
    capture::RunResult r = planner.run(p, 0.0);
    benchmark::DoNotOptimize(r.iem_kg);
  }
}
BENCHMARK(ZhangBaselineRun)->Unit(benchmark::kMillisecond);

void Wang7dofPositionPlan(benchmark::State& st) {
  const capture::Problem& p = problem("wang7dof-20.yaml", capture::TaskMode::kPosition, 3.0);
  capture::Planner planner(p.model);
  for (auto _ : st) {
    capture::PlanResult r = planner.plan(p);
    benchmark::DoNotOptimize(r.optimized.iem_kg);
  }
}
BENCHMARK(Wang7dofPositionPlan)->Unit(benchmark::kMillisecond);

void Wang7dofPosePlan(benchmark::State& st) {
  const capture::Problem& p = problem("wang7dof-20.yaml", capture::TaskMode::kPose, -1);
  capture::Planner planner(p.model);
  for (auto _ : st) {
    capture::PlanResult r = planner.plan(p);
    benchmark::DoNotOptimize(r.optimized.iem_kg);
  }
}
BENCHMARK(Wang7dofPosePlan)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

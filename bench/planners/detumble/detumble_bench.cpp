// Solve time of the detumble planner with the paper's PSO settings (10 particles, 100
// iterations, eq. 50) on the capture-instant cases of detumble.md §5. Target: under 1 ms mean on
// one core (the paper's C implementation: 24.15 ms on an i7-5600U).
#include <benchmark/benchmark.h>

#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/paper_cases.hpp"
#include "grapple/detumble/from_scenario.hpp"
#include "grapple/detumble/workspace.hpp"

namespace gd = grapple::detumble;

namespace {

// args: case (0: 20 %, 1: 50 %, 2: heavy), degree, w2 (0 or 1), constraint samples (0: auto)
void BM_SolveDetumble(benchmark::State& state) {
  static const char* kCases[] = {"20", "50", "heavy"};
  gd::DetumbleProblem p = gd::paperCase(kCases[state.range(0)]);
  p.degree = int(state.range(1));
  p.weight_effort = double(state.range(2));
  gd::PsoOptions o;
  o.constraint_samples = int(state.range(3));
  std::uint64_t seed = 1;
  for (auto _ : state) {
    o.seed = seed++;  // a different swarm each run, as in the paper's 1000 runs
    const gd::DetumbleResult r = gd::solveDetumble(p, o);
    benchmark::DoNotOptimize(r.path.duration_s);
  }
}

// The scenario's problem (wang7dof-20: its box and weights, no workspace hook), warm start on
// (arg 1) or the paper's random swarm (arg 0).
void BM_SolveScenario(benchmark::State& state) {
  const grapple::scenario::Scenario s =
      grapple::scenario::loadScenario(GRAPPLE_SOURCE_DIR "/scenarios/wang7dof-20.yaml");
  const gd::DetumbleProblem p = gd::problemFromScenarioCaptureState(s);
  gd::PsoOptions o = gd::optionsFromScenario(s);
  o.warm_start = state.range(0) != 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    o.seed = seed++;
    benchmark::DoNotOptimize(gd::solveDetumble(p, o).path.duration_s);
  }
}

// One evaluation of the objective: shortest admissible T of one design (incl. its tables).
void BM_ShortestDuration(benchmark::State& state) {
  gd::DetumbleProblem p = gd::paperCase(state.range(0) == 2 ? "heavy" : "20");
  Eigen::Vector3d x = p.phi_start_rad + Eigen::Vector3d(-0.05, 0.01, 0.02);
  for (auto _ : state) {
    benchmark::DoNotOptimize(gd::shortestDuration(p, {}, x).duration_s);
  }
}

// The participant's solve: scenario wang7dof-20 with the inverse-kinematics workspace hook
// (every evaluated particle's path checked by warm-started pose IK on the 7-DOF arm).
void BM_SolveWithWorkspace(benchmark::State& state) {
  const grapple::scenario::Scenario s =
      grapple::scenario::loadScenario(GRAPPLE_SOURCE_DIR "/scenarios/wang7dof-20.yaml");
  gd::DetumbleProblem p = gd::problemFromScenarioCaptureState(s);
  p.workspace_ok = gd::makeWorkspaceCheck(s.robot.model, s.robot.endEffector(),
                                          s.robot.initialState(),
                                          gd::graspFromScenario(s, p.phi_start_rad));
  gd::PsoOptions o = gd::optionsFromScenario(s);
  std::uint64_t seed = 1;
  for (auto _ : state) {
    o.seed = seed++;
    benchmark::DoNotOptimize(gd::solveDetumble(p, o).path.duration_s);
  }
}

}  // namespace

BENCHMARK(BM_SolveWithWorkspace)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SolveDetumble)
    ->ArgNames({"case", "m", "w2", "N"})
    ->Args({0, 4, 1, 0})
    ->Args({0, 4, 0, 0})
    ->Args({0, 4, 1, 16})  // half the samples: half the time, same cost to 2e-5, slower convergence
    ->Args({1, 4, 1, 0})
    ->Args({2, 4, 1, 0})
    ->Args({0, 8, 1, 0})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SolveScenario)->ArgName("warm")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShortestDuration)->Arg(0)->Arg(2)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();

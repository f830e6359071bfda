// Plant steps per second for the 7-DOF robot (wang7dof-20), out of contact and during contact.
// One plant step = one internal step of sim.dt_s (1 ms); in contact it runs dt / substep_s
// (100) Bullet sub-steps with the contact law. Out of contact each iteration also reads the
// robot measurement (as the participant does every control step, here every plant step).
#include <benchmark/benchmark.h>

#include <cmath>
#include <grapple/plant/impact_experiment.hpp>
#include <grapple/plant/plant.hpp>
#include <grapple/scenario/scenario.hpp>

namespace {

using grapple::plant::Actuation;
using grapple::plant::Plant;

const grapple::scenario::Scenario& wang() {
  static const grapple::scenario::Scenario s =
      grapple::scenario::loadScenario(std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/wang7dof-20.yaml");
  return s;
}

void BM_PlantStepOutOfContact(benchmark::State& state) {
  Plant p(wang());
  p.setTargetState(Eigen::Vector3d(100, 100, 100), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
                   Eigen::Vector3d::Zero());
  // Joints moving (a sinusoid plus a spring-damper about the initial configuration, as a
  // controller would keep them), away from their limits.
  Actuation a;
  a.joint_torque_Nm = Eigen::VectorXd::Zero(7);
  const Eigen::VectorXd theta0 = wang().robot.theta0_rad;
  for (auto _ : state) {
    const grapple::model::State& st = p.robot().state;
    for (int j = 0; j < 7; ++j) {
      a.joint_torque_Nm[j] = std::sin(0.7 * p.time_s() + j) - 2.0 * (st.theta_rad[j] - theta0[j]) - st.theta_dot_rad_s[j];
    }
    p.setActuation(a);
    p.step(p.dt_s());
  }
  state.counters["plant_steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                           benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlantStepOutOfContact)->Unit(benchmark::kMicrosecond);

// Whole impacts (latch off) from a 1e-7 m gap to separation: every plant step of the run is
// sub-stepped, so the rate is that of steps in contact.
void BM_PlantStepInContact(benchmark::State& state) {
  grapple::scenario::Scenario s = wang();
  s.contact.latch = false;
  Plant p(s);
  const Eigen::VectorXd theta = s.robot.theta0_rad;
  double steps = 0, substeps = 0;
  for (auto _ : state) {
    grapple::plant::setUpImpact(p, theta, 0.05, 1e-7);
    const std::size_t n0 = p.episodes().size();
    const std::uint64_t i0 = p.internalSteps(), s0 = p.contactSubsteps();
    while (p.episodes().size() == n0 || p.episodes().back().active) p.step(p.dt_s());
    steps += static_cast<double>(p.internalSteps() - i0);
    substeps += static_cast<double>(p.contactSubsteps() - s0);
  }
  state.counters["plant_steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["bullet_substeps_per_s"] = benchmark::Counter(substeps, benchmark::Counter::kIsRate);
  state.counters["steps_per_impact"] = steps / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PlantStepInContact)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

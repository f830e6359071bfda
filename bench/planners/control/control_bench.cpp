// Time per control call on the 7-DOF robot of detumble.md §5 (scenarios/wang7dof-20.yaml): the
// coordination control (eq. 33-44, target merged) and the joint-space tracker; the budget is
// the 10 ms control period (control.rate_hz = 100).
#include <benchmark/benchmark.h>

#include "grapple/control/coordination.hpp"
#include "grapple/control/from_scenario.hpp"
#include "grapple/control/joint_tracking.hpp"
#include "grapple/detumble/detumble.hpp"
#include "grapple/detumble/from_scenario.hpp"
#include "grapple/detumble/workspace.hpp"
#include "grapple/scenario/scenario.hpp"

namespace gc = grapple::control;
namespace gd = grapple::detumble;
namespace gm = grapple::model;

namespace {

struct Setup {
  grapple::scenario::Scenario sc =
      grapple::scenario::loadScenario(GRAPPLE_SOURCE_DIR "/scenarios/wang7dof-20.yaml");
  gm::State state = sc.robot.initialState();
  gd::GraspGeometry grasp;
  gd::BezierPath path;
  Setup() {
    const gd::DetumbleProblem p = gd::problemFromScenarioCaptureState(sc);
    grasp = gd::graspFromScenario(sc, p.phi_start_rad);
    path = gd::solveDetumble(p, gd::optionsFromScenario(sc)).path;
    for (int i = 0; i < state.theta_dot_rad_s.size(); ++i) state.theta_dot_rad_s[i] = 0.01 * (i + 1);
    state.w_B_I = sc.detumble.capture_state->w_B_I_rad_s;
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

void BM_CoordinationControl(benchmark::State& st) {
  const Setup& s = setup();
  const gc::CoordinationModel cm(*s.sc.robot.model, s.sc.robot.endEffector(), gc::targetEstimate(s.sc),
                                 s.grasp);
  gc::CoordinationData data(cm);
  const gc::CoordinationSettings set = gc::coordinationSettingsFromScenario(s.sc);
  const gc::CoordinationReference ref{s.path, s.state.q_IB};
  double t = 0.0;
  for (auto _ : st) {
    const gc::CoordinationResult r = gc::coordinationControl(cm, set, ref, data, s.state, t);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(data.u.data());
    t = t < 4.0 ? t + 0.01 : 0.0;
  }
}
BENCHMARK(BM_CoordinationControl);

void BM_JointTracking(benchmark::State& st) {
  const Setup& s = setup();
  const gm::Model& m = *s.sc.robot.model;
  gc::JointTrackingData data(m);
  gc::JointTrackingSettings set = gc::jointTrackingSettingsFromScenario(s.sc);
  set.base = static_cast<gc::BaseMode>(st.range(0));
  gc::JointReference r;
  r.theta_rad = s.state.theta_rad;
  r.theta_dot_rad_s = r.theta_ddot_rad_s2 = Eigen::VectorXd::Zero(m.nj());
  for (auto _ : st) {
    const gc::JointTrackingResult res = gc::jointTrackingControl(m, set, data, s.state, r);
    benchmark::DoNotOptimize(res);
    benchmark::DoNotOptimize(data.u.data());
  }
}
BENCHMARK(BM_JointTracking)->Arg(0)->Arg(1);  // 0: free base, 1: base attitude held

void BM_CoordinationModelBuild(benchmark::State& st) {  // once per capture, at the latch
  const Setup& s = setup();
  for (auto _ : st) {
    const gc::CoordinationModel cm(*s.sc.robot.model, s.sc.robot.endEffector(), gc::targetEstimate(s.sc),
                                   s.grasp);
    benchmark::DoNotOptimize(&cm);
  }
}
BENCHMARK(BM_CoordinationModelBuild);

}  // namespace

BENCHMARK_MAIN();

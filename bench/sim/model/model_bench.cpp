// Capture-quantity costs for the 7-DOF robot (target: H + C + J_f + M_ie under 5 us together on
// one core). Each iteration uses a fresh state from a pre-generated pool so nothing is cached.
#include <benchmark/benchmark.h>

#include <grapple/model/model.hpp>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace grapple::model;

struct Fixture {
  Model model = loadUrdf(std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/robots/wang7dof.urdf");
  Data data{model};
  PointRef ee = model.point("ee");
  std::vector<State> states;
  Eigen::MatrixXd Jf = Eigen::MatrixXd::Zero(6, model.nj());
  Vector6d drift = Vector6d::Zero();
  Eigen::Matrix3d I_t = Eigen::Vector3d(8.4, 12.18, 12.84).asDiagonal();
  Eigen::Vector3d r_tp{-0.35, 0.0, 0.4275};
  Eigen::Vector3d u_n{1.0, 0.0, 0.0};
  Fixture() {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 64; ++i) {
      State s = model.zeroState();
      s.q_IB = Eigen::Quaterniond(1.0, 0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)).normalized();
      s.v_B_I = 0.01 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      s.w_B_I = 0.01 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      for (int k = 0; k < model.nj(); ++k) {
        s.theta_rad[k] = 2.0 * u(rng);
        s.theta_dot_rad_s[k] = 0.1 * u(rng);
      }
      states.push_back(s);
    }
  }
  const State& next(std::size_t& i) { return states[(i++) & 63]; }
};

Fixture& fx() {
  static Fixture f;
  return f;
}

void BM_Crba(benchmark::State& st) {
  Fixture& f = fx();
  std::size_t i = 0;
  for (auto _ : st) {
    crba(f.model, f.data, f.next(i));
    benchmark::DoNotOptimize(f.data.H.data());
  }
}
BENCHMARK(BM_Crba);

void BM_NonlinearEffects(benchmark::State& st) {
  Fixture& f = fx();
  std::size_t i = 0;
  for (auto _ : st) {
    nonlinearEffects(f.model, f.data, f.next(i));
    benchmark::DoNotOptimize(f.data.C.data());
  }
}
BENCHMARK(BM_NonlinearEffects);

void BM_GeneralizedJacobian(benchmark::State& st) {
  Fixture& f = fx();
  std::size_t i = 0;
  for (auto _ : st) {
    generalizedJacobian(f.model, f.data, f.next(i), f.ee, f.Jf, f.drift);
    benchmark::DoNotOptimize(f.Jf.data());
  }
}
BENCHMARK(BM_GeneralizedJacobian);

void BM_EffectiveMassAndIem(benchmark::State& st) {
  Fixture& f = fx();
  std::size_t i = 0;
  for (auto _ : st) {
    const double m_e = effectiveMass(f.model, f.data, f.next(i), f.ee, f.u_n);
    double m_ie = integratedEffectiveMass(m_e, 20.0, f.I_t, f.r_tp, f.u_n);
    benchmark::DoNotOptimize(m_ie);
  }
}
BENCHMARK(BM_EffectiveMassAndIem);

// H, C, J_f and M_ie for one state, each call standalone (each runs its own kinematics).
void BM_AllFour(benchmark::State& st) {
  Fixture& f = fx();
  std::size_t i = 0;
  for (auto _ : st) {
    const State& s = f.next(i);
    crba(f.model, f.data, s);
    benchmark::DoNotOptimize(f.data.H.data());
    nonlinearEffects(f.model, f.data, s);
    benchmark::DoNotOptimize(f.data.C.data());
    generalizedJacobian(f.model, f.data, s, f.ee, f.Jf, f.drift);
    benchmark::DoNotOptimize(f.Jf.data());
    const double m_e = effectiveMass(f.model, f.data, s, f.ee, f.u_n);
    double m_ie = integratedEffectiveMass(m_e, 20.0, f.I_t, f.r_tp, f.u_n);
    benchmark::DoNotOptimize(m_ie);
  }
}
BENCHMARK(BM_AllFour);

// The same four sharing one kinematics pass: computeDynamics (H and C), then J_f and M_ie from it.
void BM_AllFourShared(benchmark::State& st) {
  Fixture& f = fx();
  std::size_t i = 0;
  for (auto _ : st) {
    const State& s = f.next(i);
    computeDynamics(f.model, f.data, s);
    benchmark::DoNotOptimize(f.data.H.data());
    benchmark::DoNotOptimize(f.data.C.data());
    generalizedJacobianFromDynamics(f.model, f.data, s, f.ee, f.Jf, f.drift);
    benchmark::DoNotOptimize(f.Jf.data());
    const double m_e = effectiveMassFromDynamics(f.model, f.data, f.ee, f.u_n);
    double m_ie = integratedEffectiveMass(m_e, 20.0, f.I_t, f.r_tp, f.u_n);
    benchmark::DoNotOptimize(m_ie);
  }
}
BENCHMARK(BM_AllFourShared);

void BM_ForwardKinematics(benchmark::State& st) {
  Fixture& f = fx();
  std::size_t i = 0;
  for (auto _ : st) {
    forwardKinematics(f.model, f.data, f.next(i));
    benchmark::DoNotOptimize(f.data.p_I.data());
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_ForwardDynamics(benchmark::State& st) {
  Fixture& f = fx();
  std::size_t i = 0;
  const Eigen::VectorXd tau = Eigen::VectorXd::Ones(f.model.nv());
  for (auto _ : st) {
    forwardDynamics(f.model, f.data, f.next(i), tau);
    benchmark::DoNotOptimize(f.data.phi_ddot.data());
  }
}
BENCHMARK(BM_ForwardDynamics);

}  // namespace

BENCHMARK_MAIN();

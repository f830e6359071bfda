// One btMultiBodyDynamicsWorld step of the 7-DOF robot built by grapple::bullet (no contacts),
// and Bullet's forward dynamics in our convention, for comparison with model::forwardDynamics.
#include <benchmark/benchmark.h>

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <grapple/bullet/multibody.hpp>
#include <string>

namespace {

using namespace grapple;

model::Model wang() { return model::loadUrdf(std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/robots/wang7dof.urdf"); }

void BM_BulletWorldStep1kHz(benchmark::State& st) {
  const model::Model m = wang();
  bullet::OrbitWorld w;
  auto mb = bullet::buildMultiBody(m);
  w.world->addMultiBody(mb.get());
  model::State s = m.zeroState();
  s.theta_rad.setConstant(0.3);
  bullet::setMultiBodyState(*mb, m, s);
  int i = 0;
  for (auto _ : st) {
    for (int k = 0; k < m.nj(); ++k) mb->addJointTorque(k, 0.1 * ((i + k) % 7 - 3));
    w.world->stepSimulation(1e-3, 0, 1e-3);
    ++i;
  }
  w.world->removeMultiBody(mb.get());
}
BENCHMARK(BM_BulletWorldStep1kHz);

void BM_BulletForwardDynamicsOurConvention(benchmark::State& st) {
  const model::Model m = wang();
  auto mb = bullet::buildMultiBody(m);
  model::State s = m.zeroState();
  s.theta_rad.setConstant(0.3);
  s.theta_dot_rad_s.setConstant(0.1);
  const Eigen::VectorXd tau = Eigen::VectorXd::Ones(m.nv());
  Eigen::VectorXd a(m.nv());
  for (auto _ : st) {
    bullet::bulletForwardDynamics(*mb, m, s, tau, a);
    benchmark::DoNotOptimize(a.data());
  }
}
BENCHMARK(BM_BulletForwardDynamicsOurConvention);

}  // namespace

BENCHMARK_MAIN();

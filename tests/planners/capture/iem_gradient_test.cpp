// Analytic IEM gradient vs central finite differences, on both project robots and on a tiny
// inline branched model (a tree, not a chain, to exercise the subtree sums).
#include <gtest/gtest.h>

#include <random>

#include "grapple/capture/iem_gradient.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::capture {
namespace {

IemTarget someTarget() {
  IemTarget t;
  t.mass_kg = 20.0;
  t.I_t_I_kgm2 = (Eigen::Matrix3d() << 8.4, 0.5, 0, 0.5, 12.2, -0.3, 0, -0.3, 12.8).finished();
  t.r_tp_I_m = Eigen::Vector3d(-0.35, 0.1, 0.43);
  t.u_n_I = Eigen::Vector3d(0.3, -0.2, -1.0).normalized();
  return t;
}

void checkGradient(const model::Model& m, const model::PointRef& ee, const model::State& s, const IemTarget& t) {
  model::Data d(m);
  IemWorkspace ws(m);
  Eigen::VectorXd ga(m.nj()), gf(m.nj());
  const double g1 = iemGradientAnalytic(m, d, ws, s, ee, t, ga);
  const double g2 = iemGradientCentral(m, d, ws, s, ee, t, 1e-5, gf);
  EXPECT_NEAR(g1, g2, 1e-12 * g2);
  EXPECT_NEAR(g1, integratedEffectiveMassAt(m, d, s, ee, t), 1e-12 * g1);
  EXPECT_GT(gf.norm(), 1e-4);  // a non-trivial gradient
  const double scale = std::max(1.0, gf.norm());
  EXPECT_LT((ga - gf).norm(), 1e-6 * scale) << "analytic " << ga.transpose() << "\nfd       " << gf.transpose();
}

TEST(IemGradient, Zhang3dofMatchesFiniteDifferences) {
  const scenario::Scenario sc = scenario::loadScenario(GRAPPLE_SOURCE_DIR "/scenarios/zhang3dof.yaml");
  IemTarget t;
  t.mass_kg = 200;
  t.I_t_I_kgm2 = Eigen::Matrix3d::Identity() * 100;
  t.r_tp_I_m = Eigen::Vector3d(-0.25, 0.15, 0);
  t.u_n_I = Eigen::Vector3d::UnitX();
  model::State s = sc.robot.initialState();
  for (const Eigen::Vector3d& deg : {Eigen::Vector3d(0, 150, -100), Eigen::Vector3d(10, 80, -60),
                                    Eigen::Vector3d(-17, 87, 17), Eigen::Vector3d(36, 30, -4)}) {
    s.theta_rad = deg * M_PI / 180.0;
    checkGradient(*sc.robot.model, sc.robot.endEffector(), s, t);
  }
}

TEST(IemGradient, Wang7dofMatchesFiniteDifferencesWithRotatedBase) {
  const scenario::Scenario sc = scenario::loadScenario(GRAPPLE_SOURCE_DIR "/scenarios/wang7dof-20.yaml");
  model::State s = sc.robot.initialState();
  s.p_B_I = Eigen::Vector3d(0.1, -0.2, 0.3);
  s.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 5; ++trial) {
    for (int j = 0; j < 7; ++j) s.theta_rad[j] = u(rng);
    checkGradient(*sc.robot.model, sc.robot.endEffector(), s, someTarget());
  }
}

TEST(IemGradient, BranchedInlineModel) {
  model::ModelBuilder b("tree");
  model::Inertia base{50.0, Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(10, 12, 14).asDiagonal()};
  model::Inertia link{3.0, Eigen::Vector3d(0.3, 0.02, 0), Eigen::Vector3d(0.02, 0.1, 0.11).asDiagonal()};
  b.setBase("base", base);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.5, 0, 0);
  b.addRevolute("j1", "base", X, Eigen::Vector3d::UnitZ(), "l1", link);
  X.translation() = Eigen::Vector3d(0.6, 0, 0);
  b.addRevolute("j2", "l1", X, Eigen::Vector3d::UnitY(), "l2", link);
  X.translation() = Eigen::Vector3d(0, 0.4, 0.1);
  b.addRevolute("j3", "base", X, Eigen::Vector3d(1, 1, 0).normalized(), "side", link);  // a second branch
  X.translation() = Eigen::Vector3d(0.6, 0, 0);
  X.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  b.addRevolute("j4", "l2", X, Eigen::Vector3d::UnitX(), "l3", link);
  const model::Model m = b.finalize();
  model::State s = m.zeroState();
  s.theta_rad << 0.3, -0.7, 1.1, 0.4;
  checkGradient(m, m.point("l3", Eigen::Vector3d(0.4, 0.05, 0)), s, someTarget());
}

}  // namespace
}  // namespace grapple::capture

// The Bullet plant against independent computations: conservation laws without external
// forces, Euler's torque-free solution, the model's forward dynamics, an elastic impact, the
// paper's Table 3 (capture.md §5) through the full-dynamics impact experiment, the latch, bad
// commands, joint limits and the digest.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <grapple/contact/contact_law.hpp>
#include <grapple/mission_log/state_digest.hpp>
#include <grapple/control/combined_model.hpp>
#include <grapple/detumble/workspace.hpp>
#include <grapple/model/model.hpp>
#include <grapple/plant/impact_experiment.hpp>
#include <grapple/plant/plant.hpp>
#include <grapple/scenario/impact_prediction.hpp>
#include <grapple/scenario/scenario.hpp>
#include <random>

namespace grapple::plant {
namespace {

std::string scenarioPath(const std::string& name) { return std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/" + name + ".yaml"; }
const double kDeg = M_PI / 180.0;

// Moves the target far away so the robot runs alone.
void parkTarget(Plant& p, const Eigen::Vector3d& w = Eigen::Vector3d::Zero(),
                const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  p.setTargetState(Eigen::Vector3d(100, 100, 100), q, Eigen::Vector3d::Zero(), w);
}

// Smooth internal joint torques (no external force on the system): a sinusoid on every joint
// plus a spring-damper about the scenario's configuration that keeps the joints off their limits.
Actuation wiggle(Plant& p, double amp) {
  const model::Model& m = p.model();
  const double t = p.time_s();
  const model::State& st = p.robot().state;
  const Eigen::VectorXd& theta0 = p.scenario().robot.theta0_rad;
  Actuation a;
  a.joint_torque_Nm.resize(m.nj());
  for (int j = 0; j < m.nj(); ++j) {
    a.joint_torque_Nm[j] = amp * (std::sin((0.7 + 0.3 * j) * t + j) - 2.0 * (st.theta_rad[j] - theta0[j]) -
                                  1.0 * st.theta_dot_rad_s[j]);
  }
  return a;
}

// Magnitudes the drift is relative to: sum over bodies of |m v_c| (and the target's when
// included), and of |I w| + |(c - com) x m v_c|; the largest body distance from the CoM.
struct Scales {
  double P = 0, L = 0, length = 0;
};
void accumulateScales(const model::Model& m, const model::State& s, const Eigen::Vector3d& com, Scales& sc,
                      const TargetMeasurement* t = nullptr, double m_t = 0, const Eigen::Matrix3d* I_t = nullptr) {
  model::Data d(m);
  model::forwardKinematics(m, d, s);
  double P = 0, L = 0;
  for (int i = 0; i < m.bodyCount(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const model::Inertia& in = m.body(i).inertia;
    const Eigen::Vector3d w = d.V[k].tail<3>();
    const Eigen::Vector3d v_c = d.V[k].head<3>() + w.cross(d.c_I[k] - s.p_B_I);
    P += in.mass_kg * v_c.norm();
    L += (d.R_I[k] * in.I_c_kgm2 * d.R_I[k].transpose() * w).norm() + ((d.c_I[k] - com).cross(in.mass_kg * v_c)).norm();
    sc.length = std::max(sc.length, (d.c_I[k] - com).norm());
  }
  if (t) {
    P += m_t * t->v_T_I.norm();
    L += (t->X_IT.linear() * *I_t * t->X_IT.linear().transpose() * t->w_T_I).norm() +
         ((t->X_IT.translation() - com).cross(m_t * t->v_T_I)).norm();
  }
  sc.P = std::max(sc.P, P);
  sc.L = std::max(sc.L, L);
}

struct Drift {
  double com = 0, P = 0, L = 0;
  Scales scale;
};

Drift runConservation(Plant& p, double duration_s, double dt, double amp) {
  const model::Model& m = p.model();
  Drift d;
  const RobotMeasurement r0 = p.robot();
  const double t0 = p.time_s();
  const double m_t = p.scenario().target.truth.mass_kg;
  const Eigen::Matrix3d I_t = p.scenario().target.truth.I_kgm2;
  while (p.time_s() < t0 + duration_s - 1e-9) {
    p.setActuation(wiggle(p, amp));
    EXPECT_TRUE(p.step(dt)) << p.fault();
    const RobotMeasurement& r = p.robot();
    d.com = std::max(d.com, (r.com_I - r0.com_I).norm());
    d.P = std::max(d.P, (r.P_I - r0.P_I).norm());
    d.L = std::max(d.L, (r.L_I - r0.L_I).norm());
    if (p.latched()) {
      const TargetMeasurement t = p.target();
      accumulateScales(m, r.state, r.com_I, d.scale, &t, m_t, &I_t);
    } else {
      accumulateScales(m, r.state, r.com_I, d.scale);
    }
  }
  return d;
}

scenario::Scenario wang() { return scenario::loadScenario(scenarioPath("wang7dof-20")); }
scenario::Scenario zhang() { return scenario::loadScenario(scenarioPath("zhang3dof")); }

TEST(PlantConservation, RobotAloneConservesCentreOfMassAndMomentum) {
  const scenario::Scenario s = wang();
  Plant p(s);
  parkTarget(p);
  const Drift d = runConservation(p, 20.0, 1e-3, 1.0);
  std::printf("robot alone, 20 s at 1 kHz: com drift %.3g m (scale %.3g m), P %.3g (scale %.3g), L %.3g (scale %.3g); "
              "largest projection correction per step: P %.3g, L %.3g, com %.3g\n",
              d.com, d.scale.length, d.P, d.scale.P, d.L, d.scale.L, p.maxCorrection().linear_N_s,
              p.maxCorrection().angular_N_m_s, p.maxCorrection().com_m);
  ASSERT_EQ(p.jointLimitHits(), 0u);  // limit stops are tested elsewhere
  ASSERT_GT(d.scale.P, 1.0);           // the arm really moved
  EXPECT_LT(d.com, 1e-6 * d.scale.length);
  EXPECT_LT(d.P, 1e-6 * d.scale.P);
  EXPECT_LT(d.L, 1e-6 * d.scale.L);
}

// What the projection removes: Bullet's own drift, first order in dt (halving dt halves it).
// And the corrections themselves are that per-step error: second order per step.
TEST(PlantConservation, BulletDriftIsFirstOrderAndTheProjectionOnlyRemovesIt) {
  const scenario::Scenario s = wang();
  double drift_P[2], corr[2];
  for (int i = 0; i < 2; ++i) {
    const double dt = i == 0 ? 2e-3 : 1e-3;
    PlantOptions raw;
    raw.conserve_momentum = false;
    raw.dt_s = dt;
    Plant p(s, raw);
    parkTarget(p);
    const Drift d = runConservation(p, 4.0, dt, 1.0);
    ASSERT_EQ(p.jointLimitHits(), 0u);
    drift_P[i] = d.P / d.scale.P;
    PlantOptions proj;
    proj.dt_s = dt;
    Plant q(s, proj);
    parkTarget(q);
    runConservation(q, 4.0, dt, 1.0);
    corr[i] = q.maxCorrection().linear_N_s / d.scale.P;
    std::printf("dt %.0e: raw Bullet momentum drift %.3g relative; largest projection correction %.3g relative\n", dt,
                drift_P[i], corr[i]);
  }
  EXPECT_GT(drift_P[0] / drift_P[1], 1.5);
  EXPECT_LT(drift_P[0] / drift_P[1], 3.0);
  EXPECT_GT(corr[0] / corr[1], 3.0);  // O(dt^2) per step
  EXPECT_LT(corr[1], 1e-4);
}

TEST(PlantConservation, LatchedSystemConservesCentreOfMassAndMomentum) {
  const scenario::Scenario s = zhang();
  Plant p(s);
  setUpImpact(p, Eigen::Vector3d(0, 90, -90) * kDeg, 0.2, 1e-7);
  while (!p.latched() && p.time_s() < 0.1) ASSERT_TRUE(p.step(1e-3));
  ASSERT_TRUE(p.latched());
  const Drift d = runConservation(p, 20.0, 1e-3, 20.0);
  std::printf("robot + latched target, 20 s at 1 kHz: com drift %.3g m (scale %.3g m), P %.3g (scale %.3g), L %.3g "
              "(scale %.3g); largest correction P %.3g L %.3g\n",
              d.com, d.scale.length, d.P, d.scale.P, d.L, d.scale.L, p.maxCorrection().linear_N_s,
              p.maxCorrection().angular_N_m_s);
  ASSERT_GT(d.scale.P, 1.0);
  EXPECT_LT(d.com, 1e-6 * d.scale.length);
  EXPECT_LT(d.P, 1e-6 * d.scale.P);
  EXPECT_LT(d.L, 1e-6 * d.scale.L);
}

// Torque-free axisymmetric body I = diag(A, A, C): in the body frame w3 is constant and
// (w1, w2) turns at Omega = (C - A)/A w3 (Euler's equations).
TEST(PlantTarget, TorqueFreeAxisymmetricBodyMatchesEulersSolution) {
  for (bool project : {true, false}) {
    double worst[2];
    for (int i = 0; i < 2; ++i) {
      scenario::Scenario s = wang();
      const double A = 8.0, C = 14.0;
      s.target.truth.I_kgm2 = Eigen::Vector3d(A, A, C).asDiagonal();
      PlantOptions o;
      o.conserve_momentum = project;
      o.dt_s = i == 0 ? 1e-3 : 5e-4;
      Plant p(s, o);
      const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
      const Eigen::Vector3d w0_T(0.2, 0.0, 0.5);
      parkTarget(p, q0 * w0_T, q0);
      const double Omega = (C - A) / A * w0_T.z();
      worst[i] = 0;
      while (p.time_s() < 20.0 - 1e-9) {
        ASSERT_TRUE(p.step(1e-2));
        const TargetMeasurement& t = p.target();
        const Eigen::Vector3d w_T = t.X_IT.linear().transpose() * t.w_T_I;
        const double tt = p.time_s();
        const Eigen::Vector3d exact(0.2 * std::cos(Omega * tt), 0.2 * std::sin(Omega * tt), 0.5);
        worst[i] = std::max(worst[i], (w_T - exact).norm() / 0.2);
      }
    }
    std::printf("axisymmetric torque-free body, 20 s (projection %s): worst body-rate error / |w_perp| %.3g at 1 kHz, "
                "%.3g at 2 kHz\n", project ? "on" : "off", worst[0], worst[1]);
    // Bullet integrates the attitude to first order: a small phase error that halves with dt.
    EXPECT_LT(worst[0], 5e-3);
    EXPECT_GT(worst[0] / worst[1], 1.6);
  }
}

TEST(PlantTarget, TorqueFreeAsymmetricBodyConservesEnergyAndAngularMomentum) {
  scenario::Scenario s = wang();
  const Eigen::Matrix3d I = Eigen::Vector3d(8.4, 12.18, 12.84).asDiagonal();
  s.target.truth.I_kgm2 = I;
  Plant p(s);
  const Eigen::Vector3d w0(0.3, 0.05, 0.2);
  parkTarget(p, w0);
  const double E0 = 0.5 * w0.dot(I * w0);
  const Eigen::Vector3d L0 = I * w0;
  double dE = 0, dL = 0, euler = 0, gyro = 0;
  while (p.time_s() < 20.0 - 1e-9) {
    ASSERT_TRUE(p.step(1e-2));
    const TargetMeasurement& t = p.target();
    // No torque acts: the measured Euler torque I w_dot + w x I w (differenced) is ~0, while
    // each of its two terms alone is not.
    const Eigen::Vector3d wT = t.X_IT.linear().transpose() * t.w_T_I;
    euler = std::max(euler, t.euler_torque_T_Nm.norm());
    gyro = std::max(gyro, wT.cross(I * wT).norm());
    const Eigen::Matrix3d R = t.X_IT.linear();
    const Eigen::Vector3d L = R * I * R.transpose() * t.w_T_I;
    const Eigen::Vector3d w_T = R.transpose() * t.w_T_I;
    dE = std::max(dE, std::abs(0.5 * w_T.dot(I * w_T) - E0) / E0);
    dL = std::max(dL, (L - L0).norm() / L0.norm());
  }
  std::printf("asymmetric torque-free body, 20 s: energy drift %.3g, angular momentum drift %.3g (relative); "
              "measured Euler torque %.3g N m vs |w x I w| %.3g N m\n", dE, dL, euler, gyro);
  EXPECT_LT(euler, 1e-3 * gyro);
  EXPECT_LT(dE, 1e-4);
  EXPECT_LT(dL, 1e-6);
}

// A known torque on the target: the contact force of an impact. The measured Euler torque,
// summed over the internal steps, is the angular impulse of the contact about the target CoM.
TEST(PlantTarget, EulerTorqueIntegratesToTheContactsAngularImpulse) {
  scenario::Scenario s = zhang();
  s.contact.latch = false;
  Plant p(s);
  setUpImpact(p, Eigen::Vector3d(0, 90, -90) * kDeg, 0.2, 1e-7);
  Eigen::Vector3d sum_T = Eigen::Vector3d::Zero();
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
  while (p.episodes().empty() || p.episodes().front().active) {
    ASSERT_TRUE(p.step(p.dt_s()));
    sum_T += p.target().euler_torque_T_Nm * p.dt_s();
    if (p.episodes().front().active) {
      point = p.contact().point_I;
      normal = p.contact().normal_I;
    }
    ASSERT_LT(p.time_s(), 0.1);
  }
  const TargetMeasurement& t = p.target();
  const double J = p.episodes().front().impulse_n_s;
  const Eigen::Vector3d expected_T = t.X_IT.linear().transpose() * ((point - t.X_IT.translation()).cross(-J * normal));
  std::printf("angular impulse on the target: measured [%.6g %.6g %.6g], from the contact [%.6g %.6g %.6g] N m s\n",
              sum_T.x(), sum_T.y(), sum_T.z(), expected_T.x(), expected_T.y(), expected_T.z());
  ASSERT_GT(expected_T.norm(), 0.1);
  EXPECT_LT((sum_T - expected_T).norm(), 1e-3 * expected_T.norm());
}

TEST(PlantDynamics, JointAccelerationsMatchTheModelsForwardDynamics) {
  for (const char* name : {"zhang3dof", "wang7dof-20"}) {
    const scenario::Scenario s = scenario::loadScenario(scenarioPath(name));
    const model::Model& m = *s.robot.model;
    model::Data d(m);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    double worst = 0;
    for (int trial = 0; trial < 10; ++trial) {
      PlantOptions o;
      o.dt_s = 1e-4;
      o.conserve_momentum = false;
      Plant p(s, o);
      parkTarget(p);
      model::State st = s.robot.initialState();
      st.w_B_I = 0.1 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      st.v_B_I = 0.1 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      for (int j = 0; j < m.nj(); ++j) {
        st.theta_rad[j] = 1.5 * u(rng);
        st.theta_dot_rad_s[j] = 0.5 * u(rng);
      }
      p.setRobotState(st);
      Actuation a;
      a.joint_torque_Nm = Eigen::VectorXd::NullaryExpr(m.nj(), [&] { return 5.0 * u(rng); });
      a.base_force_I_N = Eigen::Vector3d(u(rng), u(rng), u(rng));
      a.base_torque_I_Nm = Eigen::Vector3d(u(rng), u(rng), u(rng));
      p.setActuation(a);
      Eigen::VectorXd tau(m.nv());
      tau << a.base_force_I_N, a.base_torque_I_Nm, a.joint_torque_Nm;
      ASSERT_TRUE(model::forwardDynamics(m, d, st, tau));
      const Eigen::VectorXd qdd_model = d.phi_ddot.tail(m.nj());
      ASSERT_TRUE(p.step(o.dt_s));
      const Eigen::VectorXd qdd_plant = (p.robot().state.theta_dot_rad_s - st.theta_dot_rad_s) / o.dt_s;
      worst = std::max(worst, (qdd_plant - qdd_model).norm() / qdd_model.norm());
    }
    std::printf("%s: plant vs model joint accelerations, worst relative difference %.3g\n", name, worst);
    EXPECT_LT(worst, 1e-6) << name;
  }
}

// Table 3 of capture.md §5: numerical column within 3.5 %.
TEST(PlantImpact, ReproducesThePapersTable3) {
  const scenario::Scenario s = zhang();
  struct Row {
    Eigen::Vector3d deg;
    double fmax_kn;
  };
  for (const Row& row : {Row{{36, 30, -4}, 0.844}, Row{{0, 90, -90}, 1.861}, Row{{46, -45, 0}, 3.119}}) {
    const ImpactExperimentResult r = runImpactExperiment(s, row.deg * kDeg, s.contact.law, 0.2);
    std::printf("[%g, %g, %g]: F_max %.4g N (paper %.4g N, model exact %.4g N), duration %.3g ms, impulse %.4g N s, "
                "v0 %.5g m/s (model %.5g), IEM %.4g kg, %llu sub-steps\n",
                row.deg.x(), row.deg.y(), row.deg.z(), r.fmax_n, 1e3 * row.fmax_kn, r.fmax_model_exact_n,
                1e3 * r.contact_duration_s, r.impulse_n_s, r.v0_m_s, r.v0_model_m_s, r.iem_kg,
                static_cast<unsigned long long>(r.substeps));
    ASSERT_TRUE(r.separated);
    EXPECT_NEAR(r.fmax_n, 1e3 * row.fmax_kn, 0.035 * 1e3 * row.fmax_kn);
    EXPECT_NEAR(r.v0_m_s, r.v0_model_m_s, 1e-4 * r.v0_model_m_s);
  }
}

// Multibody peak vs the reduced model's exact peak (peakForceExact with the IEM), every model.
TEST(PlantImpact, AgreesWithTheReducedModelForEveryDampingModel) {
  const scenario::Scenario s = zhang();
  double worst = 0;
  for (const Eigen::Vector3d& deg : {Eigen::Vector3d(36, 30, -4), Eigen::Vector3d(0, 90, -90), Eigen::Vector3d(46, -45, 0)}) {
    for (contact::DampingModel dm : contact::kAllDampingModels) {
      for (double c_r : {0.9, 0.5}) {
        contact::ContactLaw law = s.contact.law;
        law.model = dm;
        law.restitution = c_r;
        const ImpactExperimentResult r = runImpactExperiment(s, deg * kDeg, law, 0.2);
        ASSERT_TRUE(r.separated);
        const double rel = std::abs(r.fmax_n - r.fmax_model_exact_n) / r.fmax_model_exact_n;
        worst = std::max(worst, rel);
        EXPECT_LT(rel, 0.02) << contact::dampingModelName(dm) << " c_r " << c_r << " at " << deg.transpose()
                             << ": plant " << r.fmax_n << " N, model " << r.fmax_model_exact_n << " N";
      }
    }
  }
  std::printf("worst plant vs reduced-model peak force over 3 configurations x 8 models x 2 c_r: %.3g\n", worst);
}

// Refining the contact sub-step, the multibody peak converges (first order) to the reduced
// model's exact peak: the remaining gap is integration error, not a modelling difference.
TEST(PlantImpact, PeakForceConvergesToTheReducedModelWithTheSubstep) {
  const scenario::Scenario s = zhang();
  double err[3];
  const double h[3] = {2e-5, 1e-5, 5e-6};
  for (int i = 0; i < 3; ++i) {
    ImpactExperimentOptions o;
    o.substep_s = h[i];
    const ImpactExperimentResult r = runImpactExperiment(s, Eigen::Vector3d(36, 30, -4) * kDeg, s.contact.law, 0.2, o);
    err[i] = (r.fmax_n - r.fmax_model_exact_n) / r.fmax_model_exact_n;
    std::printf("sub-step %.0e s: plant peak - model exact = %.3g relative\n", h[i], err[i]);
  }
  EXPECT_GT(err[0] / err[1], 1.7);
  EXPECT_LT(err[0] / err[1], 2.5);
  EXPECT_GT(err[1] / err[2], 1.7);
  EXPECT_LT(err[1] / err[2], 2.5);
  EXPECT_LT(std::abs(err[2]), 1e-3);
}

// c_r = 1: the law is elastic (f = 0) and the relative normal speed comes back.
TEST(PlantImpact, ElasticImpactReturnsTheRelativeNormalSpeed) {
  const scenario::Scenario s = zhang();
  contact::ContactLaw law = s.contact.law;
  law.restitution = 1.0;
  const ImpactExperimentResult r = runImpactExperiment(s, Eigen::Vector3d(0, 90, -90) * kDeg, law, 0.2);
  ASSERT_TRUE(r.separated);
  std::printf("elastic: v0 %.6g m/s, exit %.6g m/s, impulse %.5g N s vs 2 M_ie v0 = %.5g N s\n", r.v0_m_s,
              r.exit_rate_m_s, r.impulse_n_s, 2 * r.iem_kg * r.v0_m_s);
  EXPECT_NEAR(-r.exit_rate_m_s, r.v0_m_s, 2e-3 * r.v0_m_s);
  EXPECT_NEAR(r.impulse_n_s, 2 * r.iem_kg * r.v0_m_s, 0.01 * 2 * r.iem_kg * r.v0_m_s);
}

// ---- the contact trace (ContactTrace: one sample per contact sub-step of an episode) ---------

// The Bullet sub-step of a contact step, as Plant::step computes it.
double contactSubstep(const Plant& p) { return p.dt_s() / std::ceil(p.dt_s() / p.substep_s() - 1e-9); }

// The trace against the episode's own bookkeeping (exact: the same numbers, the same order) and
// the episode against the reduced model's exact peak (contact::peakForceExact with the IEM of
// the configuration), within the 2 % of PlantImpact.AgreesWithTheReducedModelForEveryDampingModel.
void expectTraceOfEpisode(const Plant& p, const ContactEpisode& e, const scenario::ImpactPrediction& pred) {
  const ContactTrace* tr = p.trace(e.id);
  ASSERT_NE(tr, nullptr);
  EXPECT_EQ(tr->episode_id, e.id);
  EXPECT_FALSE(tr->truncated());
  const std::size_t n = tr->t_s.size();
  ASSERT_GT(n, 10u);
  ASSERT_EQ(tr->penetration_m.size(), n);
  ASSERT_EQ(tr->rate_m_s.size(), n);
  ASSERT_EQ(tr->force_n.size(), n);
  EXPECT_EQ(tr->substeps, n);
  const double h = contactSubstep(p);
  // Time: from the first touch, one sub-step apart, strictly increasing, the last sub-step ends
  // at the episode's end; the sub-steps applying a force add up to the episode's duration.
  EXPECT_EQ(tr->t_s.front(), e.start_time_s);
  double worst_dt = 0, impulse = 0, peak = 0, peak_t = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      EXPECT_GT(tr->t_s[i], tr->t_s[i - 1]) << i;
      worst_dt = std::max(worst_dt, std::abs(tr->t_s[i] - tr->t_s[i - 1] - h));
    }
    EXPECT_GT(tr->penetration_m[i], 0.0) << i;
    EXPECT_GE(tr->force_n[i], 0.0) << i;
    impulse += tr->force_n[i] * h;  // the episode's order of summation
    if (tr->force_n[i] > peak) {
      peak = tr->force_n[i];
      peak_t = tr->t_s[i];
    }
  }
  EXPECT_LT(worst_dt, 1e-12);
  EXPECT_NEAR(tr->t_s.back() + h, e.end_time_s, 1e-12);
  EXPECT_NEAR(static_cast<double>(n) * h, e.duration_s, 1e-12);
  EXPECT_EQ(peak, e.peak_force_n);
  EXPECT_EQ(peak_t, e.peak_time_s);
  EXPECT_EQ(impulse, e.impulse_n_s);
  EXPECT_EQ(tr->rate_m_s.front(), e.onset_velocity_m_s);
  EXPECT_EQ(*std::max_element(tr->penetration_m.begin(), tr->penetration_m.end()), e.max_penetration_m);
  // Each sample is eq. 15 at its (d, d_dot) with the episode's lambda.
  for (std::size_t i = 0; i < n; i += n / 7) {
    EXPECT_EQ(tr->force_n[i], contact::contactForce(p.law(), e.lambda, tr->penetration_m[i], tr->rate_m_s[i])) << i;
  }
  const contact::PeakForce exact = contact::peakForceExact(p.law(), pred.iem_kg, pred.v0_m_s);
  const double rel = std::abs(peak - exact.force_n) / exact.force_n;
  std::printf("trace of episode %u (%s): %zu sub-steps of %.3g s, peak %.6g N at t = %.6f s, reduced model exact "
              "%.6g N (%.3g relative), impulse %.6g N s, v0 %.6g m/s\n",
              e.id, e.ended_by_latch ? "latch" : "separation", n, h, peak, peak_t, exact.force_n, rel, impulse,
              tr->rate_m_s.front());
  EXPECT_LT(rel, 0.02);
}

// Separation (latch off): the whole impact, compression and restitution.
TEST(PlantContactTrace, SeparationTraceIsTheEpisodeSubStepBySubStep) {
  const scenario::Scenario s = zhang();
  PlantOptions o;
  o.latch = false;
  Plant p(s, o);
  const scenario::ImpactPrediction pred = setUpImpact(p, Eigen::Vector3d(36, 30, -4) * kDeg, 0.2, 1e-7);
  while ((p.episodes().empty() || p.episodes().front().active) && p.time_s() < 0.1) ASSERT_TRUE(p.step(1e-3));
  ASSERT_EQ(p.episodes().size(), 1u);
  const ContactEpisode& e = p.episodes().front();
  ASSERT_FALSE(e.active);
  EXPECT_FALSE(e.ended_by_latch);
  expectTraceOfEpisode(p, e, pred);
  const ContactTrace& tr = *p.trace(e.id);
  // Compression then restitution: d_dot changes sign once, from v0 > 0 to < 0.
  int sign_changes = 0;
  for (std::size_t i = 1; i < tr.rate_m_s.size(); ++i) sign_changes += (tr.rate_m_s[i] < 0) != (tr.rate_m_s[i - 1] < 0);
  EXPECT_EQ(sign_changes, 1);
  EXPECT_LT(tr.rate_m_s.back(), 0.0);
}

// Capture (latch on, wang7dof-20 at its initial configuration): the trace ends at maximum
// compression, so it holds the compression phase and with it the peak.
TEST(PlantContactTrace, CaptureTraceEndsAtTheLatchWithThePeak) {
  const scenario::Scenario s = wang();
  Plant p(s);
  ASSERT_TRUE(p.latchEnabled());
  const scenario::ImpactPrediction pred = setUpImpact(p, s.robot.theta0_rad, 0.05, 1e-7);
  while (!p.latched() && p.time_s() < 0.1) ASSERT_TRUE(p.step(1e-3));
  ASSERT_TRUE(p.latched());
  ASSERT_EQ(p.episodes().size(), 1u);
  const ContactEpisode& e = p.episodes().front();
  EXPECT_TRUE(e.ended_by_latch);
  expectTraceOfEpisode(p, e, pred);
  const ContactTrace& tr = *p.trace(e.id);
  for (std::size_t i = 0; i < tr.rate_m_s.size(); ++i) EXPECT_GT(tr.rate_m_s[i], 0.0) << i;  // compressing
}

// A capacity below the episode's sub-steps keeps the first ones, counts all and says so; the
// kept samples are those of an unbounded trace. A ring of one slot gives up episode 1's trace
// when episode 2 begins.
TEST(PlantContactTrace, TruncatesBeyondItsCapacityAndReusesSlots) {
  const scenario::Scenario s = zhang();
  const Eigen::Vector3d q = Eigen::Vector3d(0, 90, -90) * kDeg;
  PlantOptions o;
  o.latch = false;
  Plant full(s, o);
  o.trace_capacity = 50;
  o.trace_slots = 1;
  Plant small(s, o);
  for (Plant* p : {&full, &small}) {
    setUpImpact(*p, q, 0.2, 1e-7);
    while ((p->episodes().empty() || p->episodes().front().active) && p->time_s() < 0.1) ASSERT_TRUE(p->step(1e-3));
    ASSERT_EQ(p->episodes().size(), 1u);
  }
  const ContactTrace& a = *full.trace(1);
  const ContactTrace& b = *small.trace(1);
  EXPECT_FALSE(a.truncated());
  EXPECT_TRUE(b.truncated());
  EXPECT_EQ(b.t_s.size(), 50u);
  EXPECT_EQ(b.substeps, a.substeps);
  EXPECT_GT(a.substeps, 50u);
  EXPECT_TRUE(std::equal(b.force_n.begin(), b.force_n.end(), a.force_n.begin()));
  EXPECT_TRUE(std::equal(b.t_s.begin(), b.t_s.end(), a.t_s.begin()));
  EXPECT_EQ(small.episodes().front().peak_force_n, full.episodes().front().peak_force_n);  // physics unchanged
  EXPECT_EQ(full.trace(2), nullptr);
  EXPECT_EQ(full.trace(0), nullptr);
  // Episode 2.
  for (Plant* p : {&full, &small}) {
    setUpImpact(*p, q, 0.2, 1e-7);
    while (p->episodes().size() < 2 && p->time_s() < 0.3) ASSERT_TRUE(p->step(1e-3));
    ASSERT_EQ(p->episodes().size(), 2u);
  }
  EXPECT_NE(full.trace(1), nullptr);
  EXPECT_NE(full.trace(2), nullptr);
  EXPECT_EQ(small.trace(1), nullptr);
  ASSERT_NE(small.trace(2), nullptr);
  EXPECT_EQ(small.trace(2)->episode_id, 2u);
}

TEST(PlantLatch, ClosesAtMaximumCompressionAndHoldsTheRelativePose) {
  const scenario::Scenario s = zhang();
  Plant p(s);
  setUpImpact(p, Eigen::Vector3d(0, 90, -90) * kDeg, 0.2, 1e-7);
  while (!p.latched() && p.time_s() < 0.1) ASSERT_TRUE(p.step(1e-3));
  ASSERT_TRUE(p.capture().has_value());
  const CaptureRecord& c = *p.capture();
  ASSERT_EQ(p.episodes().size(), 1u);
  const ContactEpisode& e = p.episodes().front();
  EXPECT_TRUE(e.ended_by_latch);
  // At the latch d_dot has just crossed zero: within one sub-step of deceleration of v0.
  EXPECT_LE(e.exit_rate_m_s, 0.0);
  EXPECT_GT(e.exit_rate_m_s, -0.02 * e.onset_velocity_m_s);
  EXPECT_GT(e.peak_force_n, 0.0);
  EXPECT_NEAR(c.time_s, e.end_time_s, 1e-12);
  // Joint torques for 2 s: the grasp frame stays where it was in the end-effector frame.
  double worst_p = 0, worst_R = 0;
  while (p.time_s() < c.time_s + 2.0) {
    p.setActuation(wiggle(p, 20.0));
    ASSERT_TRUE(p.step(1e-3));
    const Eigen::Isometry3d X_EG = p.robot().X_IE.inverse() * p.target().X_IG;
    worst_p = std::max(worst_p, (X_EG.translation() - c.X_EG.translation()).norm());
    worst_R = std::max(worst_R, Eigen::AngleAxisd(X_EG.linear() * c.X_EG.linear().transpose()).angle());
  }
  std::printf("latched 2 s: grasp-in-ee drift %.3g m, %.3g rad\n", worst_p, worst_R);
  EXPECT_LT(worst_p, 1e-4);
  EXPECT_LT(worst_R, 1e-4);
}

// The latch of a tool link whose inertia is degenerate about its axis (wang7dof's link 7,
// diag(0.4, 0.4, 0.2): its principal frame is not unique about z). The tip sphere meets the
// target's top face at 1 cm/s while the target spins as in the paper; the relative pose of the
// latch instant must be the one the constraint keeps, and the capture impulse must leave the
// pair moving as one body with the system's momentum unchanged.
// Zhang's 200 kg target latched on the reconstructed 7-DOF arm, whose tool link is 8 kg with
// 0.01-0.03 kg m^2: a mass ratio of 25 and an inertia ratio of ~3000 across the latch. The pair
// must answer a joint torque as ONE rigid body: the joint accelerations the plant produces
// equal those of the model with the target merged onto the tool link (control::combinedModel,
// our own CRBA, independent of Bullet). Bullet's iterative solver (30 Gauss-Seidel sweeps) does
// not converge at this ratio: the coupling is soft within a step, and the 100 Hz coordination
// control went unstable on it (zhang7dof, 0.2 s after the latch). The plant solves its
// constraints as an MLCP (Dantzig) instead.
TEST(PlantLatch, AHeavyTargetAndALightToolLinkAnswerATorqueAsOneRigidBody) {
  const scenario::Scenario s = scenario::loadScenario(scenarioPath("zhang7dof"));
  // Two identical plants (the plant is deterministic), latched the same way; from the same
  // state one gets a joint torque for one step, the other none. The difference of their joint
  // accelerations is the pair's response to the torque alone (velocity terms and the
  // constraint's position correction cancel): H^-1 [0; tau] of the rigid combined model.
  const auto latched = [&](Plant& p) {
    const model::Model& m = p.model();
    model::Data d(m);
    model::forwardKinematics(m, d, s.robot.initialState());
    const Eigen::Vector3d p_E = model::pointPose(m, d, s.robot.endEffector()).translation();
    const Eigen::Vector3d u_n = s.target.u_n_T;  // target at identity attitude: T = I
    const Eigen::Vector3d p_G = p_E + (p.tipRadius_m() + 5e-4) * u_n;
    p.setTargetState(p_G - s.target.p_TG_T_m, Eigen::Quaterniond::Identity(), -0.01 * u_n, Eigen::Vector3d::Zero());
    while (!p.latched()) {
      ASSERT_LT(p.time_s(), 0.2) << "no latch";
      ASSERT_TRUE(p.step(1e-3)) << p.fault();
    }
    for (int k = 0; k < 5; ++k) ASSERT_TRUE(p.step(1e-3)) << p.fault();
  };
  Plant pushed(s), free(s);
  latched(pushed);
  latched(free);
  const model::Model& m = pushed.model();
  const RobotMeasurement r0 = pushed.robot();
  ASSERT_EQ(r0.state.theta_dot_rad_s, free.robot().state.theta_dot_rad_s) << "the plants must start equal";
  const TargetMeasurement t0 = pushed.target();
  detumble::GraspGeometry g;
  g.p_T_I_m = t0.X_IT.translation();
  const Eigen::Isometry3d X_TE = t0.X_IT.inverse() * r0.X_IE;
  g.p_TE_T_m = X_TE.translation();
  g.R_TE = X_TE.linear();
  const model::Model c =
      control::combinedModel(m, s.robot.endEffector(), {s.target.truth.mass_kg, s.target.truth.I_kgm2}, g);
  model::Data dc(c);
  model::crba(c, dc, r0.state);
  Actuation a;
  a.joint_torque_Nm = Eigen::VectorXd::Zero(m.nj());
  a.joint_torque_Nm << 4.0, -2.0, 3.0, -1.5, 1.0, 0.5, -0.8;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(c.nv());
  u.tail(m.nj()) = a.joint_torque_Nm;
  const Eigen::VectorXd response_model = dc.H.ldlt().solve(u).tail(m.nj());
  pushed.setActuation(a);
  ASSERT_TRUE(pushed.step(1e-3)) << pushed.fault();
  ASSERT_TRUE(free.step(1e-3)) << free.fault();
  const Eigen::VectorXd response_plant =
      (pushed.robot().state.theta_dot_rad_s - free.robot().state.theta_dot_rad_s) / 1e-3;
  const auto row = [&](const Eigen::VectorXd& v) {
    std::string t;
    for (int j = 0; j < v.size(); ++j) t += fmt::format(" {:.6g}", v[j]);
    return t;
  };
  std::printf("response to the torque, plant: [%s]\n                 rigid model: [%s] rad/s^2\n",
              row(response_plant).c_str(), row(response_model).c_str());
  EXPECT_LT((response_plant - response_model).norm(), 1e-3 * response_model.norm());
}

TEST(PlantLatch, KeepsTheRelativePoseOfTheLatchInstantForADegenerateInertiaLink) {
  const scenario::Scenario s = wang();
  Plant p(s);
  const model::Model& m = p.model();
  const int tool = s.robot.endEffector().body;
  const Eigen::Vector3d I_tool = m.body(tool).inertia.I_c_kgm2.diagonal();
  ASSERT_EQ(I_tool.x(), I_tool.y()) << "the test needs a tool link with a degenerate inertia";
  const model::State s0 = s.robot.initialState();
  model::Data d(m);
  model::forwardKinematics(m, d, s0);
  const Eigen::Vector3d p_E = model::pointPose(m, d, s.robot.endEffector()).translation();
  const Eigen::Vector3d phi(0.1554, 0.0, 0.0), w_T(0.0, 0.0, -0.06);  // detumble.md §5
  const Eigen::Matrix3d R_IT = (Eigen::AngleAxisd(phi.x(), Eigen::Vector3d::UnitZ())).toRotationMatrix();
  const Eigen::Vector3d z_T = R_IT.col(2);
  const Eigen::Vector3d p_G = p_E - (p.tipRadius_m() + 5e-4) * z_T;
  const Eigen::Vector3d p_T = p_G - R_IT * s.target.p_TG_T_m;
  p.setTargetState(p_T, Eigen::Quaterniond(R_IT), 0.01 * z_T - w_T.cross(p_G - p_T), w_T);
  RobotMeasurement before;
  TargetMeasurement t_before;
  while (!p.latched()) {
    ASSERT_LT(p.time_s(), 0.2) << "no latch";
    before = p.robot();
    t_before = p.target();
    ASSERT_TRUE(p.step(1e-3)) << p.fault();
  }
  ASSERT_TRUE(p.capture().has_value());
  const CaptureRecord c = *p.capture();
  EXPECT_GT(c.impulse_I.head<3>().norm(), 0.0);
  // Right after the impulse: the tip link and the target move as one rigid body.
  const Eigen::Vector3d p_E_c = c.robot.X_IE.translation();
  const Eigen::Vector3d v_T_at_E = c.target.v_T_I + c.target.w_T_I.cross(p_E_c - c.target.X_IT.translation());
  EXPECT_LT((c.robot.V_E.head<3>() - v_T_at_E).norm(), 1e-9);
  EXPECT_LT((c.robot.V_E.tail<3>() - c.target.w_T_I).norm(), 1e-9);
  // Through the rest of the latch step and the next control steps: the relative pose of the
  // latch instant, to 1e-6 m and 1e-6 rad.
  auto poseError = [&](double& dp, double& dR) {
    const Eigen::Isometry3d X_EG = p.robot().X_IE.inverse() * p.target().X_IG;
    dp = (X_EG.translation() - c.X_EG.translation()).norm();
    dR = Eigen::AngleAxisd(X_EG.linear() * c.X_EG.linear().transpose()).angle();
  };
  double dp = 0, dR = 0;
  poseError(dp, dR);
  std::printf("latch step: relative pose moved %.3g m, %.3g rad; impulse |f| %.4g N s, |n| %.4g N m s\n", dp, dR,
              c.impulse_I.head<3>().norm(), c.impulse_I.tail<3>().norm());
  EXPECT_LT(dp, 1e-6);
  EXPECT_LT(dR, 1e-6);
  double worst_p = 0, worst_R = 0;
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(p.step(1e-2)) << p.fault();
    poseError(dp, dR);
    worst_p = std::max(worst_p, dp);
    worst_R = std::max(worst_R, dR);
  }
  std::printf("latched 1 s, no actuation: relative pose moved %.3g m, %.3g rad\n", worst_p, worst_R);
  EXPECT_LT(worst_p, 1e-6);
  EXPECT_LT(worst_R, 1e-6);
  // The capture impulse is internal: the system's momentum is what robot + target had before.
  const double M = m.totalMass_kg(), m_t = s.target.truth.mass_kg;
  const Eigen::Vector3d com = (M * before.com_I + m_t * t_before.X_IT.translation()) / (M + m_t);
  const Eigen::Matrix3d R = t_before.X_IT.linear();
  const Eigen::Vector3d P0 = before.P_I + m_t * t_before.v_T_I;
  const Eigen::Vector3d L0 = before.L_I + (before.com_I - com).cross(before.P_I) +
                             R * s.target.truth.I_kgm2 * R.transpose() * t_before.w_T_I +
                             (t_before.X_IT.translation() - com).cross(m_t * t_before.v_T_I);
  EXPECT_LT((c.robot.P_I - P0).norm(), 1e-9 * (1.0 + P0.norm()));
  EXPECT_LT((c.robot.L_I - L0).norm(), 1e-9 * (1.0 + L0.norm()));
}

TEST(PlantLatch, DisabledLatchLetsTheBodiesSeparate) {
  scenario::Scenario s = zhang();
  s.contact.latch = false;
  Plant p(s);
  setUpImpact(p, Eigen::Vector3d(0, 90, -90) * kDeg, 0.2, 1e-7);
  while (p.time_s() < 0.05) ASSERT_TRUE(p.step(1e-3));
  EXPECT_FALSE(p.latched());
  ASSERT_EQ(p.episodes().size(), 1u);
  EXPECT_FALSE(p.episodes().front().active);
  EXPECT_GT(p.contact().gap_m, 0.0);
}

TEST(PlantCommands, RejectsNaNAndWrongJointCountAndKeepsThePreviousActuation) {
  const scenario::Scenario s = wang();
  Plant p(s);
  Actuation good;
  good.joint_torque_Nm = Eigen::VectorXd::Constant(7, 0.25);
  p.setActuation(good);
  Actuation nan = good;
  nan.joint_torque_Nm[2] = std::nan("");
  try {
    p.setActuation(nan);
    ADD_FAILURE() << "NaN accepted";
  } catch (const PlantError& e) {
    EXPECT_NE(std::string(e.what()).find("joint_torque_Nm[2]"), std::string::npos) << e.what();
  }
  Actuation inf = good;
  inf.base_torque_I_Nm.y() = INFINITY;
  EXPECT_THROW(p.setActuation(inf), PlantError);
  Actuation shorter;
  shorter.joint_torque_Nm = Eigen::VectorXd::Zero(3);
  try {
    p.setActuation(shorter);
    ADD_FAILURE() << "wrong joint count accepted";
  } catch (const PlantError& e) {
    EXPECT_NE(std::string(e.what()).find("3 values"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("7 joints"), std::string::npos) << e.what();
  }
  ASSERT_TRUE(p.step(1e-3));
  EXPECT_EQ(p.robot().tau_applied_Nm, good.joint_torque_Nm);
}

TEST(PlantLimits, JointLimitIsEnforcedAndReported) {
  const scenario::Scenario s = wang();
  Plant p(s);
  parkTarget(p);
  Actuation a;
  a.joint_torque_Nm = Eigen::VectorXd::Zero(7);
  a.joint_torque_Nm[6] = 2.0;  // the wrist roll, pushed into its upper limit
  p.setActuation(a);
  double worst_over = 0;
  while (p.time_s() < 10.0) {
    ASSERT_TRUE(p.step(1e-3));
    worst_over = std::max(worst_over, p.robot().state.theta_rad[6] - s.robot.upper_rad[6]);
  }
  std::printf("joint 7 pushed into its limit: worst overshoot %.3g rad\n", worst_over);
  EXPECT_LT(worst_over, 1e-2);
  EXPECT_EQ(p.robot().at_limit[6], 1);
  EXPECT_EQ(p.robot().at_limit[0], 0);
  EXPECT_GE(p.jointLimitHits(), 1u);
}

// The digest of mission.md's state_digest (the plant node's, mission_log/state_digest.hpp).
using Digest = mission_log::StateDigest;

std::string runDigest(double torque) {
  const scenario::Scenario s = wang();
  Plant p(s);
  Digest d;
  Actuation a;
  a.joint_torque_Nm = Eigen::VectorXd::Constant(7, torque);
  p.setActuation(a);
  for (int k = 0; k < 200; ++k) {
    p.step(1e-2);
    const RobotMeasurement& r = p.robot();
    for (int j = 0; j < 7; ++j) d.add(r.state.theta_rad[j]);
    d.add(p.target().w_T_I.x());
  }
  return d.hex();
}

TEST(PlantDigest, EqualRunsGiveEqualDigestsAndDifferentRunsDiffer) {
  EXPECT_EQ(runDigest(0.1), runDigest(0.1));
  EXPECT_NE(runDigest(0.1), runDigest(0.1 + 1e-12));
  Digest a, b;
  a.add(1.0);
  b.add(-1.0);
  EXPECT_NE(a.value(), b.value());
  Digest empty;
  EXPECT_EQ(empty.hex(), "cbf29ce484222325");  // FNV-1a 64 offset basis
}

}  // namespace
}  // namespace grapple::plant

// Every shipped scenario loads, and carries the spec's numbers (capture.md §5, detumble.md §5).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "grapple/model/model.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::scenario {
namespace {

namespace fs = std::filesystem;

std::string scenarioPath(const std::string& name) {
  return std::string(GRAPPLE_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

TEST(ShippedScenarios, EveryFileLoads) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(std::string(GRAPPLE_SOURCE_DIR) + "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW({
      try {
        loadScenario(entry.path().string());
      } catch (const ScenarioError& e) {
        ADD_FAILURE() << e.what();
        throw;
      }
    });
    ++count;
  }
  EXPECT_GE(count, 2);
}

TEST(ShippedScenarios, Zhang3dofMatchesCaptureSpec) {
  for (const char* name : {"zhang3dof", "zhang3dof-baseline"}) {
    SCOPED_TRACE(name);
    const Scenario s = loadScenario(scenarioPath(name));
    EXPECT_EQ(s.robot.model->nj(), 3);
    EXPECT_NEAR(s.robot.theta0_rad[0], 0.0, 1e-15);
    EXPECT_NEAR(s.robot.theta0_rad[1], 150.0 * M_PI / 180.0, 1e-15);
    EXPECT_NEAR(s.robot.theta0_rad[2], -100.0 * M_PI / 180.0, 1e-15);
    EXPECT_DOUBLE_EQ(s.target.truth.mass_kg, 200.0);
    EXPECT_EQ(s.target.truth.I_kgm2, Eigen::Matrix3d(Eigen::Vector3d::Constant(100.0).asDiagonal()));
    EXPECT_EQ(s.target.p_T_I_m, Eigen::Vector3d(2.75, 1.45, 0.0));
    EXPECT_NEAR(s.target.w_T_I_rad_s.z(), 2.0 * M_PI / 180.0, 1e-15);
    EXPECT_EQ(s.target.p_TG_T_m, Eigen::Vector3d(-0.25, 0.15, 0.0));
    // "With the target at its initial attitude the capture point is [2.5, 1.6, 0] m."
    const Eigen::Vector3d p_G_I = s.target.p_T_I_m + s.target.q_IT * s.target.p_TG_T_m;
    EXPECT_LT((p_G_I - Eigen::Vector3d(2.5, 1.6, 0.0)).norm(), 1e-12);
    EXPECT_EQ(s.contact.law.model, contact::DampingModel::kHerbertMcWhannell);
    EXPECT_DOUBLE_EQ(s.contact.law.stiffness, 1e9);
    EXPECT_DOUBLE_EQ(s.contact.law.exponent, 1.5);
    EXPECT_DOUBLE_EQ(s.contact.law.restitution, 0.9);
    EXPECT_DOUBLE_EQ(s.capture.duration_s, 180.0);
    EXPECT_DOUBLE_EQ(s.capture.approach_speed_m_s, 0.2);
    // The target turns exactly once in the task time (capture.md §5).
    EXPECT_NEAR(s.target.w_T_I_rad_s.z() * s.capture.duration_s, 2.0 * M_PI, 1e-12);
  }
  EXPECT_TRUE(loadScenario(scenarioPath("zhang3dof")).capture.optimize);
  EXPECT_FALSE(loadScenario(scenarioPath("zhang3dof-baseline")).capture.optimize);
}

}  // namespace
}  // namespace grapple::scenario

namespace grapple::scenario {
namespace {

struct WangCase {
  const char* name;
  double m_true, Ixx, Iyy, Izz;     // detumble.md §5 true target
  double m_est, Ex, Ey, Ez;         // estimated (table; heavy: our 20 % offset)
  double kd, kp;
  double t_capture;
  double q[4], w_b[3], euler[3], rates[3];
};

const WangCase kWang[] = {
    {"wang7dof-20", 20, 8.4, 12.18, 12.84, 24, 10.08, 14.616, 15.408, 4, 5, 23.60,
     {0.9547, -0.0979, 0.2807, 0.0104}, {3.883e-3, -6.085e-3, 1.467e-3}, {0.1554, 0, 0}, {-0.06, 0, 0}},
    {"wang7dof-50", 20, 8.4, 12.18, 12.84, 30, 12.60, 18.27, 19.26, 6, 10, 23.60,
     {0.9547, -0.0979, 0.2807, 0.0104}, {3.883e-3, -6.085e-3, 1.467e-3}, {0.1554, 0, 0}, {-0.06, 0, 0}},
    {"wang7dof-heavy", 100, 18.45, 30.18, 32.84, 120, 22.14, 36.216, 39.408, 4, 6, 29.02,
     {0.9620, 0.0647, 0.2624, 0.0393}, {2.000e-3, -0.033e-3, 5.234e-3}, {-0.1124, -0.6708, 0.3707},
     {-0.0786, -0.0270, 0.0325}},
};

// The reconstructed 7-DOF layout (capture.md §6) as loaded from robots/zhang7dof.urdf: at zero
// joint angles every joint origin and axis in the base frame as the table gives them, the link
// CoMs mid-segment (link 7: 0.3 m from its joint), masses and cylinder inertias, and the
// end-effector point at (2.4, 0.4, 0) m.
TEST(ShippedScenarios, Zhang7dofUrdfIsTheReconstructedLayout) {
  for (const char* name : {"zhang7dof", "zhang7dof-pose", "zhang7dof-baseline"}) {
    SCOPED_TRACE(name);
    const Scenario s = loadScenario(scenarioPath(name));
    const model::Model& m = *s.robot.model;
    ASSERT_EQ(m.nj(), 7);
    model::Data d(m);
    model::State st = m.zeroState();
    model::forwardKinematics(m, d, st);
    const Eigen::Vector3d origin[7] = {{0, -0.6, 0}, {0.2, -0.6, 0}, {0.2, -0.4, 0}, {1.2, -0.4, 0},
                                       {2.2, -0.4, 0}, {2.2, -0.2, 0}, {2.4, -0.2, 0}};
    const Eigen::Vector3d axis[7] = {Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                     Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(),
                                     Eigen::Vector3d::UnitY()};
    const Eigen::Vector3d com[7] = {{0.1, -0.6, 0}, {0.2, -0.5, 0}, {0.7, -0.4, 0}, {1.7, -0.4, 0},
                                    {2.2, -0.3, 0}, {2.3, -0.2, 0}, {2.4, 0.1, 0}};
    const double mass[7] = {5, 5, 10, 10, 5, 5, 8};
    const double length[7] = {0.2, 0.2, 1.0, 1.0, 0.2, 0.2, 0.2};  // link 7's inertia: L = 0.2 m
    for (int j = 0; j < 7; ++j) {
      SCOPED_TRACE("joint " + std::to_string(j + 1));
      const int b = j + 1;
      EXPECT_LT((d.p_I[b] - origin[j]).norm(), 1e-12);
      EXPECT_LT((d.R_I[b] * m.body(b).axis_B - axis[j]).norm(), 1e-12);
      EXPECT_LT((d.c_I[b] - com[j]).norm(), 1e-12);
      const model::Inertia& in = m.body(b).inertia;
      EXPECT_DOUBLE_EQ(in.mass_kg, mass[j]);
      const double r = 0.05, axial = mass[j] * r * r / 2, perp = mass[j] * (3 * r * r + length[j] * length[j]) / 12;
      const Eigen::Vector3d diag = in.I_c_kgm2.diagonal();
      EXPECT_NEAR(diag.minCoeff(), axial, 1e-9);
      EXPECT_NEAR(diag.maxCoeff(), perp, 1e-9);
    }
    const Eigen::Isometry3d ee = model::pointPose(m, d, s.robot.endEffector());
    EXPECT_LT((ee.translation() - Eigen::Vector3d(2.4, 0.4, 0)).norm(), 1e-12);
    EXPECT_DOUBLE_EQ(m.body(0).inertia.mass_kg, 1000.0);
    EXPECT_EQ(m.body(0).inertia.I_c_kgm2, Eigen::Matrix3d(500.0 * Eigen::Matrix3d::Identity()));
    EXPECT_DOUBLE_EQ(s.target.truth.mass_kg, 200.0);
    // The target's position is ours (the scenario says why): its grasp point at the capture time
    // (a spherical inertia: the rate is constant) is where the paper's Table 7 baseline final
    // configuration puts the end-effector at the start base pose, within 2 mm.
    model::State paper = m.zeroState();
    paper.theta_rad = Eigen::Matrix<double, 7, 1>(-0.81, 90.80, 68.96, -47.37, 67.83, 91.01, -0.92) * M_PI / 180.0;
    model::forwardKinematics(m, d, paper);
    const Eigen::Vector3d w = s.target.w_T_I_rad_s;
    const Eigen::Quaterniond q_tc = Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * s.capture.duration_s, w.normalized())) * s.target.q_IT;
    const Eigen::Vector3d grasp_tc = s.target.p_T_I_m + q_tc * s.target.p_TG_T_m;
    EXPECT_LT((grasp_tc - model::pointPose(m, d, s.robot.endEffector()).translation()).norm(), 2e-3);
    EXPECT_LT((s.target.w_T_I_rad_s - Eigen::Vector3d(1, -0.5, 2) * M_PI / 180.0).norm(), 1e-15);
    EXPECT_EQ(s.target.p_TG_T_m, Eigen::Vector3d(-0.25, 0.15, 0.1));
    EXPECT_DOUBLE_EQ(s.capture.duration_s, 157.0);
  }
}

TEST(ShippedScenarios, Wang7dofMatchesDetumbleSpec) {
  for (const WangCase& c : kWang) {
    SCOPED_TRACE(c.name);
    const Scenario s = loadScenario(scenarioPath(c.name));
    EXPECT_EQ(s.robot.model->nj(), 7);
    EXPECT_DOUBLE_EQ(s.target.truth.mass_kg, c.m_true);
    EXPECT_EQ(s.target.truth.I_kgm2.diagonal(), Eigen::Vector3d(c.Ixx, c.Iyy, c.Izz));
    EXPECT_NEAR(s.estimate.mass.mass_kg, c.m_est, 1e-12);
    EXPECT_LT((s.estimate.mass.I_kgm2.diagonal() - Eigen::Vector3d(c.Ex, c.Ey, c.Ez)).norm(), 1e-12);
    EXPECT_EQ(s.target.p_TG_T_m, Eigen::Vector3d(-0.35, 0.0, 0.4275));
    EXPECT_EQ(s.detumble.torque_limit_nm, Eigen::Vector3d::Constant(0.6));
    EXPECT_EQ(s.detumble.pso.particles, 10);
    EXPECT_TRUE(s.detumble.pso.warm_start);  // default
    EXPECT_EQ(s.detumble.pso.iterations, 100);
    EXPECT_DOUBLE_EQ(s.detumble.pso.c1, 1.496);
    EXPECT_DOUBLE_EQ(s.detumble.pso.c2, 1.496);
    EXPECT_DOUBLE_EQ(s.detumble.pso.w_max, 0.7298);
    EXPECT_DOUBLE_EQ(s.detumble.pso.w_min, 0.4);
    EXPECT_DOUBLE_EQ(s.control.base.kd_per_s, c.kd);
    EXPECT_DOUBLE_EQ(s.control.base.kp_per_s2, c.kp);
    EXPECT_DOUBLE_EQ(s.control.ee.kd_per_s, c.kd);
    EXPECT_DOUBLE_EQ(s.control.ee.kp_per_s2, c.kp);
    ASSERT_TRUE(s.detumble.capture_state.has_value());
    const CaptureState& cs = *s.detumble.capture_state;
    EXPECT_DOUBLE_EQ(cs.time_s, c.t_capture);
    const Eigen::Vector4d q(c.q[0], c.q[1], c.q[2], c.q[3]);
    EXPECT_LT((Eigen::Vector4d(cs.q_IB.w(), cs.q_IB.x(), cs.q_IB.y(), cs.q_IB.z()) - q.normalized()).norm(), 1e-12);
    EXPECT_EQ(cs.w_B_I_rad_s, Eigen::Vector3d(c.w_b[0], c.w_b[1], c.w_b[2]));
    EXPECT_EQ(cs.euler_zyx_rad, Eigen::Vector3d(c.euler[0], c.euler[1], c.euler[2]));
    EXPECT_EQ(cs.euler_rates_rad_s, Eigen::Vector3d(c.rates[0], c.rates[1], c.rates[2]));
    // The final attitude search box contains the capture attitude.
    EXPECT_TRUE((s.detumble.final_euler_min_rad.array() < cs.euler_zyx_rad.array()).all());
    EXPECT_TRUE((s.detumble.final_euler_max_rad.array() > cs.euler_zyx_rad.array()).all());
  }
}

// Our approach choice: the grasp point starts 0.3 m ahead of the end-effector along the contact
// normal, and the end-effector is outside the target box (checked with the model's FK).
TEST(ShippedScenarios, Wang7dofTargetStartsAheadOfTheEndEffector) {
  for (const WangCase& c : kWang) {
    SCOPED_TRACE(c.name);
    const Scenario s = loadScenario(scenarioPath(c.name));
    const model::Model& m = *s.robot.model;
    model::Data data(m);
    const model::State x0 = s.robot.initialState();
    model::forwardKinematics(m, data, x0);
    const Eigen::Vector3d p_E_I = model::pointPose(m, data, s.robot.endEffector()).translation();
    const Eigen::Vector3d p_G_I = s.target.p_T_I_m + s.target.q_IT * s.target.p_TG_T_m;
    const Eigen::Vector3d u_n_I = s.target.q_IT * s.target.u_n_T;
    const Eigen::Vector3d gap = p_G_I - p_E_I;
    EXPECT_NEAR(gap.dot(u_n_I), 0.3, 2e-4);                       // 4-digit positions in the file
    EXPECT_LT((gap - gap.dot(u_n_I) * u_n_I).norm(), 2e-4);
    // End-effector outside the box (in T, beyond the half size on some axis).
    const Eigen::Vector3d p_E_T = s.target.q_IT.conjugate() * (p_E_I - s.target.p_T_I_m);
    EXPECT_TRUE((p_E_T.cwiseAbs().array() > 0.5 * s.target.shape.box_size_m.array()).any());
    // The grasp point lies on the box surface it is approached through (top face, z = +h/2).
    EXPECT_NEAR(s.target.p_TG_T_m.z(), 0.5 * s.target.shape.box_size_m.z(), 1e-12);
  }
}

}  // namespace
}  // namespace grapple::scenario

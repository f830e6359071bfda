// Scenario loader: every error class names file, key path and line; shipped scenarios load.
#include "grapple/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace grapple::scenario {
namespace {

namespace fs = std::filesystem;

// Tiny planar 3-joint arm, limits +-180 deg, tool frame on a fixed joint.
constexpr const char* kUrdf = R"(<?xml version="1.0"?>
<robot name="tiny3">
  <link name="base"><inertial><mass value="500"/><origin xyz="0 0 0"/>
    <inertia ixx="200" iyy="200" izz="200" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l1"><inertial><mass value="5"/><origin xyz="0.7 0 0"/>
    <inertia ixx="0.01" iyy="0.82" izz="0.82" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="6"/><origin xyz="0.8 0 0"/>
    <inertia ixx="0.01" iyy="1.28" izz="1.28" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l3"><inertial><mass value="4"/><origin xyz="0.25 0 0"/>
    <inertia ixx="0.001" iyy="0.09" izz="0.09" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0.6 0 0"/><axis xyz="0 0 1"/><limit lower="-3.14159265358979" upper="3.14159265358979" effort="100" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="1.4 0 0"/><axis xyz="0 0 1"/><limit lower="-3.14159265358979" upper="3.14159265358979" effort="100" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="1.6 0 0"/><axis xyz="0 0 1"/><limit lower="-3.14159265358979" upper="3.14159265358979" effort="100" velocity="1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="l3"/><child link="tool"/>
    <origin xyz="0.5 0 0"/></joint>
</robot>
)";

// A valid scenario; tests break one line of it.
constexpr const char* kGood = R"(name: tiny
robot:
  urdf: robots/tiny3.urdf
  end_effector_link: tool
  initial_joints_deg: [0, 150, -100]
  base:
    position_m: [0, 0, 0]
    quaternion_wxyz: [1, 0, 0, 0]
target:
  mass_kg: 200
  inertia_kgm2: [100, 100, 100]
  shape:
    box_size_m: [0.5, 0.3, 0.5]
  position_m: [2.75, 1.45, 0]
  euler_zyx_deg: [0, 0, 0]
  angular_velocity_deg_s: [0, 0, 2]
  grasp:
    point_m: [-0.25, 0.15, 0]
    normal: [1, 0, 0]
estimate:
  offset: 0.2
contact:
  model: herbert-mcwhannell
  stiffness_n_per_m_pow_a: 1.0e9
  exponent: 1.5
  restitution: 0.9
capture:
  duration_s: 180
  approach_speed_m_s: 0.2
detumble:
  torque_limit_nm: 0.6
  pso:
    particles: 10
    seed: 7
    warm_start: false
sim:
  dt_s: 0.001
)";

class ScenarioFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("grapple_scenario_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "robots");
    std::ofstream(dir_ / "robots" / "tiny3.urdf") << kUrdf;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& text) {
    const std::string path = (dir_ / "case.yaml").string();
    std::ofstream(path) << text;
    return path;
  }
  // kGood with the first occurrence of `from` replaced by `to`.
  static std::string edit(const std::string& from, const std::string& to) {
    std::string s = kGood;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  }
  // 1-based line of the first line containing `needle`.
  static int lineOf(const std::string& text, const std::string& needle) {
    const auto at = text.find(needle);
    EXPECT_NE(at, std::string::npos) << needle;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  }
  // Loads `text`, expects a ScenarioError naming file:line, the key and each of `parts`.
  void expectError(const std::string& text, const std::string& key, int line,
                   std::initializer_list<std::string> parts = {}) {
    const std::string path = write(text);
    try {
      loadScenario(path);
      ADD_FAILURE() << "no error for key " << key;
    } catch (const ScenarioError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path + ":" + std::to_string(line) + ":"), std::string::npos)
          << "want " << path << ":" << line << " in: " << msg;
      EXPECT_NE(msg.find(key), std::string::npos) << "want key " << key << " in: " << msg;
      for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << p << " in: " << msg;
    }
  }
  fs::path dir_;
};

TEST_F(ScenarioFiles, GoodScenarioLoadsWithRelativeUrdfAndDefaults) {
  const Scenario s = loadScenario(write(kGood));
  EXPECT_EQ(s.name, "tiny");
  EXPECT_TRUE(fs::equivalent(s.robot.urdf_path, dir_ / "robots" / "tiny3.urdf"));
  ASSERT_EQ(s.robot.theta0_rad.size(), 3);
  EXPECT_NEAR(s.robot.theta0_rad[1], 150.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(s.target.w_T_I_rad_s.z(), 2.0 * M_PI / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.estimate.mass.mass_kg, 240.0);
  EXPECT_DOUBLE_EQ(s.estimate.mass.I_kgm2(2, 2), 120.0);
  EXPECT_EQ(s.contact.law.model, contact::DampingModel::kHerbertMcWhannell);
  EXPECT_EQ(s.detumble.torque_limit_nm, Eigen::Vector3d::Constant(0.6));
  EXPECT_EQ(s.detumble.pso.seed, 7u);
  EXPECT_EQ(s.detumble.pso.iterations, 100);  // default
  EXPECT_FALSE(s.detumble.pso.warm_start);
  EXPECT_DOUBLE_EQ(s.sim.end_time_s, 240.0);  // default: capture duration + 60 s
  EXPECT_TRUE(s.contact.latch);
  EXPECT_EQ(s.robot.model->nj(), 3);
}

TEST_F(ScenarioFiles, ReplanBoundsLoadAndMustBePositive) {
  const Scenario d = loadScenario(write(kGood));
  EXPECT_DOUBLE_EQ(d.capture.replan_ee_error_m, 0.02);  // documented defaults
  EXPECT_DOUBLE_EQ(d.capture.replan_target_error_m, 0.02);
  const Scenario s = loadScenario(write(edit("  approach_speed_m_s: 0.2\n",
                                             "  approach_speed_m_s: 0.2\n  replan_ee_error_m: 0.005\n"
                                             "  replan_target_error_m: 0.01\n")));
  EXPECT_DOUBLE_EQ(s.capture.replan_ee_error_m, 0.005);
  EXPECT_DOUBLE_EQ(s.capture.replan_target_error_m, 0.01);
  const std::string t = edit("  approach_speed_m_s: 0.2\n", "  approach_speed_m_s: 0.2\n  replan_ee_error_m: -1\n");
  expectError(t, "capture.replan_ee_error_m", lineOf(t, "replan_ee_error_m"), {"> 0", "-1"});
}

// The force-limited approach (issue 15): optional, > 0 and finite; with it the approach speed is
// an upper bound only if the file gave one.
TEST_F(ScenarioFiles, MaxContactForceLoadsAndMustBePositiveAndFinite) {
  const Scenario d = loadScenario(write(kGood));
  EXPECT_FALSE(d.capture.max_contact_force_n);  // absent: today's behaviour
  EXPECT_TRUE(d.capture.approach_speed_given);
  const std::string with = "  approach_speed_m_s: 0.2\n  max_contact_force_n: 450.5\n";
  const Scenario s = loadScenario(write(edit("  approach_speed_m_s: 0.2\n", with)));
  ASSERT_TRUE(s.capture.max_contact_force_n);
  EXPECT_DOUBLE_EQ(*s.capture.max_contact_force_n, 450.5);
  EXPECT_DOUBLE_EQ(s.capture.approach_speed_m_s, 0.2);
  const Scenario u = loadScenario(write(edit("  approach_speed_m_s: 0.2\n", "  max_contact_force_n: 450.5\n")));
  EXPECT_FALSE(u.capture.approach_speed_given) << "no upper bound on the speed";
  for (const auto& [value, parts] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"-3", {"> 0", "-3"}}, {"0", {"> 0"}}, {".nan", {"finite", ".nan"}}, {".inf", {"finite"}},
           {"lots", {"lots"}}, {"[100]", {"expected a number", "[100]"}}}) {
    const std::string t = edit("  approach_speed_m_s: 0.2\n", "  approach_speed_m_s: 0.2\n  max_contact_force_n: " + value + "\n");
    SCOPED_TRACE(value);
    const std::string path = write(t);
    try {
      loadScenario(path);
      ADD_FAILURE() << "no error for " << value;
    } catch (const ScenarioError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path + ":" + std::to_string(lineOf(t, "max_contact_force_n")) + ":"), std::string::npos) << msg;
      EXPECT_NE(msg.find("capture.max_contact_force_n"), std::string::npos) << msg;
      for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << p << " in: " << msg;
    }
  }
}

TEST_F(ScenarioFiles, UnknownKey) {
  const std::string t = edit("  exponent: 1.5\n", "  exponent: 1.5\n  exponnent: 2\n");
  expectError(t, "contact.exponnent", lineOf(t, "exponnent"), {"unknown key", "restitution"});
  const std::string top = edit("sim:\n", "simulation:\n");
  expectError(top, "simulation", lineOf(top, "simulation"), {"unknown key"});
}

TEST_F(ScenarioFiles, WrongType) {
  const std::string t = edit("mass_kg: 200", "mass_kg: heavy");
  expectError(t, "target.mass_kg", lineOf(t, "heavy"), {"expected a number", "heavy"});
  const std::string b = edit("seed: 7", "seed: [7]");
  expectError(b, "detumble.pso.seed", lineOf(b, "seed"), {"[7]"});
  const std::string w = edit("warm_start: false", "warm_start: sometimes");
  expectError(w, "detumble.pso.warm_start", lineOf(w, "sometimes"), {"sometimes"});
  const std::string m = edit("  shape:\n    box_size_m: [0.5, 0.3, 0.5]\n", "  shape: box\n");
  expectError(m, "target.shape", lineOf(m, "shape: box"), {"expected a mapping", "box"});
}

TEST_F(ScenarioFiles, NonFiniteNumber) {
  const std::string t = edit("1.0e9", ".inf");
  expectError(t, "contact.stiffness_n_per_m_pow_a", lineOf(t, ".inf"), {"finite", ".inf"});
  const std::string n = edit("[2.75, 1.45, 0]", "[2.75, .nan, 0]");
  expectError(n, "target.position_m[1]", lineOf(n, ".nan"), {"finite"});
}

TEST_F(ScenarioFiles, NegativeMass) {
  const std::string t = edit("mass_kg: 200", "mass_kg: -200");
  expectError(t, "target.mass_kg", lineOf(t, "-200"), {"> 0", "-200"});
}

TEST_F(ScenarioFiles, InertiaNotPositiveDefinite) {
  const std::string t = edit("[100, 100, 100]", "[[1, 2, 0], [2, 1, 0], [0, 0, 1]]");
  expectError(t, "target.inertia_kgm2", lineOf(t, "[[1, 2"), {"positive definite", "[[1, 2, 0]"});
  const std::string tri = edit("[100, 100, 100]", "[1, 1, 5]");
  expectError(tri, "target.inertia_kgm2", lineOf(tri, "[1, 1, 5]"), {"triangle"});
  const std::string asym = edit("[100, 100, 100]", "[[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]");
  expectError(asym, "target.inertia_kgm2", lineOf(asym, "[[1, 0.1"), {"symmetric"});
}

TEST_F(ScenarioFiles, RestitutionOutsideUnitInterval) {
  const std::string t = edit("restitution: 0.9", "restitution: 1.2");
  expectError(t, "contact.restitution", lineOf(t, "1.2"), {"(0, 1]", "1.2"});
  const std::string z = edit("restitution: 0.9", "restitution: 0");
  expectError(z, "contact.restitution", lineOf(z, "restitution"), {"(0, 1]"});
}

TEST_F(ScenarioFiles, NonUnitQuaternion) {
  const std::string t = edit("[1, 0, 0, 0]", "[1, 0.1, 0, 0]");
  expectError(t, "robot.base.quaternion_wxyz", lineOf(t, "[1, 0.1"), {"not unit", "[1, 0.1, 0, 0]"});
}

TEST_F(ScenarioFiles, JointAngleOutsideLimits) {
  const std::string t = edit("[0, 150, -100]", "[0, 190, -100]");
  expectError(t, "robot.initial_joints_deg[1]", lineOf(t, "190"), {"j2", "190", "limits"});
}

TEST_F(ScenarioFiles, WrongJointCount) {
  const std::string t = edit("[0, 150, -100]", "[0, 150]");
  expectError(t, "robot.initial_joints_deg", lineOf(t, "[0, 150]"), {"expected 3", "got 2", "j1, j2, j3"});
}

TEST_F(ScenarioFiles, MissingUrdf) {
  const std::string t = edit("robots/tiny3.urdf", "robots/nothere.urdf");
  expectError(t, "robot.urdf", lineOf(t, "nothere"), {"not found", "robots/nothere.urdf"});
}

TEST_F(ScenarioFiles, MalformedUrdf) {
  std::ofstream(dir_ / "robots" / "broken.urdf") << "<robot name=\"x\"><link name=\"a\">";
  const std::string t = edit("robots/tiny3.urdf", "robots/broken.urdf");
  expectError(t, "robot.urdf", lineOf(t, "broken"), {"bad URDF", "broken.urdf"});
}

TEST_F(ScenarioFiles, MissingRequiredKey) {
  const std::string t = edit("  mass_kg: 200\n", "");
  expectError(t, "target.mass_kg", lineOf(t, "target:"), {"missing"});
}

TEST_F(ScenarioFiles, UnknownEndEffectorLink) {
  const std::string t = edit("end_effector_link: tool", "end_effector_link: hand");
  expectError(t, "robot.end_effector_link", lineOf(t, "hand"), {"hand"});
}

TEST_F(ScenarioFiles, UnknownContactModel) {
  const std::string t = edit("herbert-mcwhannell", "hertz");
  expectError(t, "contact.model", lineOf(t, "hertz"), {"hertz", "hunt-crossley", "hu-guo"});
}

TEST_F(ScenarioFiles, ConflictingAlternatives) {
  const std::string t = edit("  offset: 0.2\n", "  offset: 0.2\n  mass_kg: 30\n");
  expectError(t, "estimate.offset", lineOf(t, "offset"), {"not both"});
  const std::string o = edit("  euler_zyx_deg: [0, 0, 0]\n", "  euler_zyx_deg: [0, 0, 0]\n  quaternion_wxyz: [1, 0, 0, 0]\n");
  expectError(o, "target.quaternion_wxyz", lineOf(o, "target:"), {"at most one"});
}

TEST_F(ScenarioFiles, DuplicateKey) {
  const std::string t = edit("  exponent: 1.5\n", "  exponent: 1.5\n  exponent: 2.0\n");
  expectError(t, "contact.exponent", lineOf(t, "exponent: 2.0"), {"duplicate"});
}

TEST_F(ScenarioFiles, YamlSyntaxError) {
  const std::string t = edit("  exponent: 1.5\n", "  exponent: [1.5\n");
  const std::string path = write(t);
  try {
    loadScenario(path);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("syntax"), std::string::npos) << e.what();
  }
}

TEST_F(ScenarioFiles, MissingScenarioFile) {
  EXPECT_THROW(loadScenario((dir_ / "none.yaml").string()), ScenarioError);
}

// Euler conversions against an independent construction: the rotation matrix product and a
// central finite difference of the attitude.
TEST(Euler, QuaternionIsRzRyRx) {
  const Eigen::Vector3d e(0.3, -0.7, 1.1);
  const Eigen::Matrix3d R = quaternionFromEulerZyx(e).toRotationMatrix();
  auto rz = [](double a) { Eigen::Matrix3d m; m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1; return m; };
  auto ry = [](double a) { Eigen::Matrix3d m; m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a); return m; };
  auto rx = [](double a) { Eigen::Matrix3d m; m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a); return m; };
  EXPECT_LT((R - rz(e[0]) * ry(e[1]) * rx(e[2])).norm(), 1e-14);
}

TEST(Euler, RatesMapToInertialAngularVelocity) {
  const Eigen::Vector3d e(-0.1124, -0.6708, 0.3707), rates(-0.0786, -0.0270, 0.0325);
  const double h = 1e-6;
  const Eigen::Matrix3d Rp = quaternionFromEulerZyx(e + h * rates).toRotationMatrix();
  const Eigen::Matrix3d Rm = quaternionFromEulerZyx(e - h * rates).toRotationMatrix();
  const Eigen::Matrix3d R = quaternionFromEulerZyx(e).toRotationMatrix();
  const Eigen::Matrix3d W = (Rp - Rm) / (2 * h) * R.transpose();  // skew(w_I)
  const Eigen::Vector3d w_fd(W(2, 1), W(0, 2), W(1, 0));
  EXPECT_LT((angularVelocityFromEulerRates(e, rates) - w_fd).norm(), 1e-9);
}

}  // namespace
}  // namespace grapple::scenario

// URDF loader: the two project robots load with the spec's numbers, and bad input throws a
// ModelError whose message names the file and the offending link/joint.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "test_models.hpp"

namespace grapple::model {
namespace {

using test::robotPath;

TEST(Urdf, Zhang3DofLoadsWithSpecNumbers) {
  const Model m = loadUrdf(robotPath("zhang3dof.urdf"));
  EXPECT_EQ(m.nj(), 3);
  EXPECT_EQ(m.nv(), 9);
  EXPECT_EQ(m.bodyCount(), 4);
  EXPECT_NEAR(m.totalMass_kg(), 500.0 + 5 + 6 + 4, 1e-12);
  ASSERT_EQ(m.jointNames().size(), 3u);
  EXPECT_EQ(m.jointNames()[0], "joint1");
  EXPECT_EQ(m.jointNames()[2], "joint3");
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(m.jointLowerLimits_rad()[k], -M_PI, 1e-12);
    EXPECT_NEAR(m.jointUpperLimits_rad()[k], M_PI, 1e-12);
    EXPECT_TRUE(std::isinf(m.jointEffortLimits_Nm()[k]));
  }
  EXPECT_EQ(m.bodyIndex("ee"), 3);  // merged into link3
  const PointRef ee = m.point("ee");
  EXPECT_NEAR((ee.p_body_m - Eigen::Vector3d(0.5, 0, 0)).norm(), 0.0, 1e-15);
  ASSERT_EQ(m.collisionSpheres().size(), 1u);
  EXPECT_EQ(m.collisionSpheres()[0].body, 3);
}

TEST(Urdf, Wang7DofLoadsWithSpecNumbers) {
  const Model m = loadUrdf(robotPath("wang7dof.urdf"));
  EXPECT_EQ(m.nj(), 7);
  EXPECT_EQ(m.nv(), 13);
  EXPECT_NEAR(m.totalMass_kg(), 200.0 + 4 + 8 + 2 + 6 + 2 + 2 + 5, 1e-12);
  EXPECT_NEAR(m.jointUpperLimits_rad()[6], 170.0 * M_PI / 180.0, 1e-12);
  // Table 1 axes J1 z, J2 x, J3 y, J4 x, J5 y, J6 x, J7 z.
  const int axis[7] = {2, 0, 1, 0, 1, 0, 2};
  for (int k = 0; k < 7; ++k)
    EXPECT_NEAR(m.body(k + 1).axis_B[axis[k]], 1.0, 1e-15) << "joint " << k + 1;
  // Base inertia diag(50, 100, 100) at the base frame origin.
  EXPECT_NEAR(m.body(0).inertia.I_c_kgm2(0, 0), 50.0, 1e-12);
  EXPECT_NEAR(m.body(0).inertia.c_m.norm(), 0.0, 1e-15);
  // End-effector at zero angles: b0 + sum(a_i + b_i), from Table 1 by hand.
  Data d(m);
  forwardKinematics(m, d, m.zeroState());
  const Eigen::Vector3d ee = pointPose(m, d, m.point("ee")).translation();
  const Eigen::Vector3d expect(0.9, 0.084 + 0.084 - 1.36 - 0.084 - 0.96 + 0.084 - 0.09,
                               -0.6 + 0.256 + 0.084 + 0.09 + 0.084 + 0.09 + 0.084 + 0.33);
  EXPECT_NEAR((ee - expect).norm(), 0.0, 1e-12) << ee.transpose();
  ASSERT_EQ(m.collisionSpheres().size(), 1u);
  EXPECT_EQ(m.collisionSpheres()[0].link, "ee");
  EXPECT_EQ(m.collisionSpheres()[0].body, 7);
}

class UrdfErrors : public ::testing::Test {
 protected:
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) {
    std::filesystem::create_directories(dir_);
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  const std::filesystem::path dir_ = std::filesystem::temp_directory_path() /
                                     ("grapple_urdf_test_" + std::to_string(::getpid()));
  static std::string robot(const std::string& body) { return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n" + body + "</robot>\n"; }
  static std::string link(const std::string& name, const std::string& mass = "1",
                          const std::string& inertia = "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"") {
    return "<link name=\"" + name + "\"><inertial><mass value=\"" + mass + "\"/><inertia " + inertia +
           "/></inertial></link>\n";
  }
  static std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                           const std::string& child, const std::string& axis = "0 0 1") {
    return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
           "\"/><child link=\"" + child + "\"/><axis xyz=\"" + axis +
           "\"/><limit lower=\"-1\" upper=\"1\" effort=\"5\" velocity=\"1\"/></joint>\n";
  }
  static void expectError(const std::string& path, const std::vector<std::string>& needles) {
    try {
      loadUrdf(path);
      ADD_FAILURE() << "no ModelError for " << path;
    } catch (const ModelError& e) {
      const std::string msg = e.what();
      for (const std::string& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
    }
  }
};

TEST_F(UrdfErrors, GoodMinimalFileLoads) {
  const std::string p = write("ok.urdf", robot(link("base") + link("l1") + joint("j1", "revolute", "base", "l1")));
  const Model m = loadUrdf(p);
  EXPECT_EQ(m.nj(), 1);
  EXPECT_NEAR(m.jointEffortLimits_Nm()[0], 5.0, 0.0);
  EXPECT_NEAR(m.jointUpperLimits_rad()[0], 1.0, 0.0);
}

TEST_F(UrdfErrors, ContinuousJointHasInfiniteLimits) {
  const std::string p = write("cont.urdf", robot(link("base") + link("l1") + joint("j1", "continuous", "base", "l1")));
  const Model m = loadUrdf(p);
  EXPECT_TRUE(std::isinf(m.jointUpperLimits_rad()[0]) && m.jointUpperLimits_rad()[0] > 0);
  EXPECT_TRUE(std::isinf(m.jointLowerLimits_rad()[0]) && m.jointLowerLimits_rad()[0] < 0);
}

TEST_F(UrdfErrors, InertialOriginRotatesTheInertia) {
  const std::string p = write("rpy.urdf", robot(
      "<link name=\"base\"><inertial><origin xyz=\"0.1 0.2 0.3\" rpy=\"0 0 1.5707963267948966\"/><mass value=\"2\"/>"
      "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"2\" iyz=\"0\" izz=\"2.5\"/></inertial></link>\n" +
      link("l1") + joint("j1", "revolute", "base", "l1")));
  const Model m = loadUrdf(p);
  const Eigen::Matrix3d I = m.body(0).inertia.I_c_kgm2;
  EXPECT_NEAR(I(0, 0), 2.0, 1e-12);  // the principal x axis now lies along link y
  EXPECT_NEAR(I(1, 1), 1.0, 1e-12);
  EXPECT_NEAR(I(2, 2), 2.5, 1e-12);
  EXPECT_NEAR(I(0, 1), 0.0, 1e-12);
  EXPECT_NEAR((m.body(0).inertia.c_m - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), 0.0, 1e-15);
}

TEST_F(UrdfErrors, MissingFile) { expectError("/nonexistent/dir/robot.urdf", {"/nonexistent/dir/robot.urdf", "cannot open"}); }

TEST_F(UrdfErrors, MalformedXml) {
  const std::string p = write("bad.urdf", "<robot name=\"r\"><link name=\"base\"><inertial>");
  expectError(p, {p, "malformed"});
}

TEST_F(UrdfErrors, NegativeMass) {
  const std::string p = write("neg.urdf", robot(link("base") + link("arm", "-2") + joint("j1", "revolute", "base", "arm")));
  expectError(p, {p, "'arm'", "-2"});
}

TEST_F(UrdfErrors, ZeroMass) {
  const std::string p = write("zero.urdf", robot(link("base") + link("arm", "0") + joint("j1", "revolute", "base", "arm")));
  expectError(p, {p, "'arm'", "mass"});
}

TEST_F(UrdfErrors, NonPositiveDefiniteInertia) {
  const std::string p = write("npd.urdf", robot(link("base") +
      link("arm", "1", "ixx=\"1\" ixy=\"2\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"") + joint("j1", "revolute", "base", "arm")));
  expectError(p, {p, "'arm'", "positive definite"});
}

TEST_F(UrdfErrors, TriangleInequality) {
  const std::string p = write("tri.urdf", robot(link("base") +
      link("arm", "1", "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"1\"") + joint("j1", "revolute", "base", "arm")));
  expectError(p, {p, "'arm'", "triangle"});
}

TEST_F(UrdfErrors, UnsupportedJoint) {
  const std::string p = write("prism.urdf", robot(link("base") + link("slider") + joint("slide", "prismatic", "base", "slider")));
  expectError(p, {p, "'slide'", "prismatic"});
}

TEST_F(UrdfErrors, ZeroAxis) {
  const std::string p = write("axis.urdf", robot(link("base") + link("arm") + joint("j1", "revolute", "base", "arm", "0 0 0")));
  expectError(p, {p, "'j1'", "axis"});
}

TEST_F(UrdfErrors, NotATree) {
  const std::string p = write("loop.urdf", robot(link("base") + link("a") + link("b") + joint("j1", "revolute", "base", "a") +
                                                 joint("j2", "revolute", "base", "b") + joint("j3", "revolute", "a", "b")));
  expectError(p, {p});
}

TEST_F(UrdfErrors, MovingLinkWithoutMass) {
  const std::string p = write("nomass.urdf", robot(link("base") + "<link name=\"ghost\"/>\n" + joint("j1", "revolute", "base", "ghost")));
  expectError(p, {p, "'ghost'"});
}

TEST(ModelNames, UnknownLinkAndJointAreNamed) {
  const Model m = loadUrdf(robotPath("zhang3dof.urdf"));
  try {
    m.bodyIndex("no_such_link");
    ADD_FAILURE();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_link"), std::string::npos);
  }
  EXPECT_THROW(m.point("gripper"), ModelError);
  EXPECT_THROW(m.jointIndex("joint9"), ModelError);
}

TEST(ModelBuilder, MergedFixedLinkKeepsMassAndFrame) {
  const Model m = test::branchedModel();
  EXPECT_EQ(m.nj(), 4);
  EXPECT_EQ(m.bodyIndex("l2tip"), m.bodyIndex("l2"));
  EXPECT_NEAR(m.totalMass_kg(), 30 + 2 + 1.5 + 0.5 + 0.8 + 3, 1e-12);
  EXPECT_NEAR(m.body(2).inertia.mass_kg, 2.0, 1e-12);  // l2 + l2tip
}

TEST(ModelBuilder, FixedLinkOffsetIsReexpressed) {
  ModelBuilder b;
  b.setBase("base", test::inertia(1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), {1, 1, 1}));
  const Eigen::Matrix3d Rz90 = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.addFixed("f", "base", test::pose({1, 0, 0}, Rz90), "flange");
  b.addRevolute("j", "flange", test::pose({0, 1, 0}, Eigen::Matrix3d::Identity()), {1, 0, 0}, "arm",
                test::inertia(1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), {1, 1, 1}));
  const Model m = b.finalize();
  const PointRef p = m.point("flange", {1, 0, 0});
  EXPECT_EQ(p.body, 0);
  EXPECT_NEAR((p.p_body_m - Eigen::Vector3d(1, 1, 0)).norm(), 0.0, 1e-15);
  // joint origin (0,1,0) in the flange frame = (0,0,0) in the base frame
  EXPECT_NEAR(m.body(1).p_PJ_P.norm(), 0.0, 1e-15);
  EXPECT_NEAR((m.body(1).axis_B - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((m.body(1).R_PJ - Rz90).norm(), 0.0, 1e-15);
}

TEST(ModelBuilder, RejectsBadInput) {
  ModelBuilder b;
  EXPECT_THROW(b.addFixed("f", "base", Eigen::Isometry3d::Identity(), "x"), ModelError);  // no base yet
  b.setBase("base", test::inertia(1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), {1, 1, 1}));
  EXPECT_THROW(b.addFixed("f", "nowhere", Eigen::Isometry3d::Identity(), "x"), ModelError);
  EXPECT_THROW(b.addFixed("f", "base", Eigen::Isometry3d::Identity(), "base"), ModelError);  // duplicate link
}

}  // namespace
}  // namespace grapple::model

// Coordination control (detumble.md §4): the rigid-grasp reference against finite differences,
// the feedback-linearization identity on the true combined dynamics, and the error paths.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "capture_case.hpp"
#include "grapple/control/coordination.hpp"
#include "grapple/detumble/detumble.hpp"

namespace gc = grapple::control;
namespace gd = grapple::detumble;
namespace gm = grapple::model;
namespace gt = grapple::control::testing;

namespace {

// A valid quartic path from the capture attitude and rates (eq. 18) turning to phi_s + delta in T.
gd::BezierPath quartic(const Eigen::Vector3d& phi_s, const Eigen::Vector3d& phi_dot_s,
                       const Eigen::Vector3d& delta, double T) {
  gd::BezierPath p;
  p.degree = 4;
  p.duration_s = T;
  p.control_points.resize(3, 5);
  p.control_points.col(0) = phi_s;
  p.control_points.col(1) = phi_s + (T / 4.0) * phi_dot_s;
  for (int j = 2; j <= 4; ++j) p.control_points.col(j) = phi_s + delta;
  return p;
}

// Rotation vector of R_a R_b^T (small angles).
Eigen::Vector3d rotvec(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
  const Eigen::AngleAxisd aa(Ra * Rb.transpose());
  return aa.angle() * aa.axis();
}

struct Fixture {
  gt::CaptureCase c;
  gd::BezierPath path;
  gc::CoordinationReference ref;
};

Fixture makeFixture() {
  Fixture s{gt::makeCaptureCase("wang7dof-20.yaml"), {}, {}};
  s.path = quartic(s.c.phi_s_rad, s.c.phi_dot_s_rad_s, Eigen::Vector3d(-0.08, 0.03, -0.02), 5.0);
  s.ref.path = s.path;
  s.ref.q_IB_d = s.c.state.q_IB;
  return s;
}

// The state moved off the reference in every coordinate (so every feedback term is active).
gm::State perturbed(const gm::State& s0) {
  gm::State s = s0;
  s.v_B_I += Eigen::Vector3d(0.01, -0.02, 0.015);
  s.w_B_I += Eigen::Vector3d(0.01, 0.02, -0.01);
  s.q_IB = (s.q_IB * Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d(1, 2, 3).normalized())))
               .normalized();
  for (int i = 0; i < s.theta_rad.size(); ++i) {
    s.theta_rad[i] += 0.03 * std::sin(3.0 + i);
    s.theta_dot_rad_s[i] += 0.05 * std::cos(1.0 + 2 * i);
  }
  return s;
}

}  // namespace

TEST(EndEffectorReference, DerivativesMatchFiniteDifferences) {
  const Fixture s = makeFixture();
  const double h = 1e-5;
  for (double t : {0.0 + 2 * h, 1.3, 2.5, 4.9}) {
    const gc::EndEffectorReference r = gc::endEffectorReference(s.path, s.c.grasp, t);
    const gc::EndEffectorReference rp = gc::endEffectorReference(s.path, s.c.grasp, t + h);
    const gc::EndEffectorReference rm = gc::endEffectorReference(s.path, s.c.grasp, t - h);
    EXPECT_LT(((rp.p_E_I_m - rm.p_E_I_m) / (2 * h) - r.v_E_I_m_s).norm(), 1e-8) << t;
    EXPECT_LT(((rp.v_E_I_m_s - rm.v_E_I_m_s) / (2 * h) - r.a_E_I_m_s2).norm(), 1e-8) << t;
    const Eigen::Vector3d w_fd =
        rotvec(rp.q_IE.toRotationMatrix(), rm.q_IE.toRotationMatrix()) / (2 * h);
    EXPECT_LT((w_fd - r.w_E_I_rad_s).norm(), 1e-8) << t;
    EXPECT_LT(((rp.w_E_I_rad_s - rm.w_E_I_rad_s) / (2 * h) - r.w_dot_E_I_rad_s2).norm(), 1e-8) << t;
    // The target's CoM stays put: ee point minus R_T p_TE is the capture position.
    const Eigen::Matrix3d R_IT = r.q_IE.toRotationMatrix() * s.c.grasp.R_TE.transpose();
    EXPECT_LT((r.p_E_I_m - R_IT * s.c.grasp.p_TE_T_m - s.c.grasp.p_T_I_m).norm(), 1e-12);
  }
  // At the capture instant the reference is the grasped end-effector itself.
  const gc::EndEffectorReference r0 = gc::endEffectorReference(s.path, s.c.grasp, 0.0);
  gm::Data d(*s.c.robot);
  gm::forwardKinematics(*s.c.robot, d, s.c.state);
  const Eigen::Isometry3d X = gm::pointPose(*s.c.robot, d, s.c.ee);
  const gm::Vector6d V = gm::pointVelocity(*s.c.robot, d, s.c.ee);
  EXPECT_LT((X.translation() - r0.p_E_I_m).norm(), 1e-9);
  EXPECT_LT(rotvec(X.linear(), r0.q_IE.toRotationMatrix()).norm(), 1e-9);
  EXPECT_LT((V.head<3>() - r0.v_E_I_m_s).norm(), 1e-9);
  EXPECT_LT((V.tail<3>() - r0.w_E_I_rad_s).norm(), 1e-9);
}

// With estimate = truth, the true combined dynamics under u give exactly the commanded
// [w_B_dot; r_e_ddot; w_E_dot] = y (eq. 42), and no force on the base.
TEST(FeedbackLinearization, TrueDynamicsGiveTheCommandedTaskAccelerations) {
  const Fixture s = makeFixture();
  const gc::TargetMassProperties truth = gc::targetTruth(s.c.sc);
  const gc::CoordinationModel cm(*s.c.robot, s.c.ee, truth, s.c.grasp);
  const gm::Model plant = gc::combinedModel(*s.c.robot, s.c.ee, truth, s.c.grasp);
  gc::CoordinationData data(cm);
  gm::Data dp(plant);
  Eigen::MatrixXd J(6, plant.nv());

  gc::CoordinationSettings variants[3];
  variants[0] = gc::coordinationSettingsFromScenario(s.c.sc);
  variants[0].nullspace_damping_per_s = 0.0;  // the paper's law
  variants[1] = variants[0];
  variants[1].nullspace_damping_per_s = 2.0;
  variants[2] = variants[0];
  // (pinv_damping > 0 is damped least squares: J_m J_m^+ != E, the identity is then not exact.)
  variants[2].ee_attitude = {7.0, 3.0};
  for (const gc::CoordinationSettings& set : variants)
    for (const gm::State& st : {s.c.state, perturbed(s.c.state)})
      for (double t : {0.0, 1.7, 6.0}) {
        const gc::CoordinationResult r = gc::coordinationControl(cm, set, s.ref, data, st, t);
        ASSERT_EQ(r.status, gc::ControlStatus::kOk);
        EXPECT_EQ(data.u.head<3>(), Eigen::Vector3d::Zero());
        ASSERT_TRUE(gm::forwardDynamics(plant, dp, st, data.u));
        const Eigen::VectorXd qdd = dp.phi_ddot;
        gm::forwardKinematics(plant, dp, st);
        gm::pointJacobian(plant, dp, s.c.ee, J);
        const gm::Vector6d x_e_ddot = J * qdd + gm::pointJacobianDotTimesV(plant, dp, st, s.c.ee);
        grapple::control::Vector9d achieved;
        achieved << qdd.segment<3>(3), x_e_ddot;
        const double scale = 1.0 + data.y.norm();
        EXPECT_LT((achieved - data.y).norm(), 1e-9 * scale)
            << "t " << t << "\nachieved " << achieved.transpose() << "\ncommanded " << data.y.transpose();
        // The joint accelerations are the minimum-norm ones (plus the null-space term).
        Eigen::MatrixXd N = Eigen::MatrixXd::Identity(7, 7) - data.J_m_pinv * J.rightCols(7);
        const Eigen::VectorXd null_part = N * qdd.tail(7);
        EXPECT_LT((null_part + set.nullspace_damping_per_s * N * st.theta_dot_rad_s).norm(), 1e-9);
      }

  // The same check fails with a 20 % wrong estimate: the identity is not vacuous.
  const gc::CoordinationModel wrong(*s.c.robot, s.c.ee, gc::targetEstimate(s.c.sc), s.c.grasp);
  gc::CoordinationData dw(wrong);
  const gm::State st = perturbed(s.c.state);
  ASSERT_EQ(gc::coordinationControl(wrong, variants[0], s.ref, dw, st, 1.0).status, gc::ControlStatus::kOk);
  ASSERT_TRUE(gm::forwardDynamics(plant, dp, st, dw.u));
  gm::forwardKinematics(plant, dp, st);
  gm::pointJacobian(plant, dp, s.c.ee, J);
  const gm::Vector6d x_e_ddot = J * dp.phi_ddot + gm::pointJacobianDotTimesV(plant, dp, st, s.c.ee);
  EXPECT_GT((x_e_ddot - dw.y.tail<6>()).norm(), 1e-4);
}

// A base attitude error and a base rate are opposed: the commanded base angular acceleration
// points back to the held attitude (sign of eq. 44).
TEST(FeedbackLinearization, BaseAttitudeErrorIsCorrected) {
  const Fixture s = makeFixture();
  const gc::CoordinationModel cm(*s.c.robot, s.c.ee, gc::targetTruth(s.c.sc), s.c.grasp);
  gc::CoordinationData data(cm);
  gc::CoordinationSettings set;
  set.base_attitude = {0.0, 5.0};
  gm::State st = s.c.state;
  st.w_B_I.setZero();
  const Eigen::Vector3d axis(0, 0, 1);
  st.q_IB = (Eigen::Quaterniond(Eigen::AngleAxisd(0.01, axis)) * s.c.state.q_IB).normalized();
  gc::coordinationControl(cm, set, s.ref, data, st, 0.0);
  // The base is turned by +0.01 about z (in I): the command turns it back, ~ -kp 0.005 about z.
  EXPECT_NEAR(data.y(2), -5.0 * std::sin(0.005), 1e-9);
  EXPECT_NEAR(data.y.head<2>().norm(), 0.0, 1e-12);
}

TEST(CoordinationErrors, BadInputsThrowControlError) {
  const Fixture s = makeFixture();
  const gc::CoordinationModel cm(*s.c.robot, s.c.ee, gc::targetEstimate(s.c.sc), s.c.grasp);
  gc::CoordinationData data(cm);
  const gc::CoordinationSettings set;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  gm::State st = s.c.state;
  st.theta_dot_rad_s[3] = nan;
  EXPECT_THROW(gc::coordinationControl(cm, set, s.ref, data, st, 0.0), gc::ControlError);
  st = s.c.state;
  st.w_B_I.x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(gc::coordinationControl(cm, set, s.ref, data, st, 0.0), gc::ControlError);
  st = s.c.state;
  st.q_IB.coeffs() *= 2.0;
  EXPECT_THROW(gc::coordinationControl(cm, set, s.ref, data, st, 0.0), gc::ControlError);
  st = s.c.state;
  st.theta_rad.resize(6);
  try {
    gc::coordinationControl(cm, set, s.ref, data, st, 0.0);
    ADD_FAILURE() << "no throw";
  } catch (const gc::ControlError& e) {
    EXPECT_NE(std::string(e.what()).find("6 joint angles"), std::string::npos) << e.what();
  }
  EXPECT_THROW(gc::coordinationControl(cm, set, s.ref, data, s.c.state, nan), gc::ControlError);
  gc::CoordinationSettings neg;
  neg.ee_position.kp_per_s2 = -1.0;
  EXPECT_THROW(gc::coordinationControl(cm, neg, s.ref, data, s.c.state, 0.0), gc::ControlError);
  neg = {};
  neg.pinv_damping = nan;
  EXPECT_THROW(gc::coordinationControl(cm, neg, s.ref, data, s.c.state, 0.0), gc::ControlError);
  // The state is fine after all that.
  EXPECT_EQ(gc::coordinationControl(cm, set, s.ref, data, s.c.state, 0.0).status, gc::ControlStatus::kOk);
  EXPECT_TRUE(data.u.allFinite());

  // Too few joints for J_m^+ (the planar 3-DOF robot).
  const grapple::scenario::Scenario z =
      grapple::scenario::loadScenario(GRAPPLE_SOURCE_DIR "/scenarios/zhang3dof.yaml");
  EXPECT_THROW(gc::CoordinationModel(*z.robot.model, z.robot.endEffector(), gc::targetEstimate(z), {}),
               gc::ControlError);
}

// An arm whose six joint axes coincide (J_m has rank 1): a reported status with zero torques,
// not an exception or NaN.
TEST(CoordinationErrors, SingularJacobianIsAStatus) {
  gm::ModelBuilder b("degenerate");
  gm::Inertia in{1.0, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0.1, 0.1, 0.1).asDiagonal()};
  b.setBase("base", {100.0, Eigen::Vector3d::Zero(), Eigen::Vector3d(10, 10, 10).asDiagonal()});
  std::string parent = "base";
  for (int i = 1; i <= 6; ++i) {
    const std::string link = std::string("l").append(std::to_string(i));
    b.addRevolute(std::string("j").append(std::to_string(i)), parent, Eigen::Isometry3d::Identity(), Eigen::Vector3d::UnitZ(),
                  link, in);
    parent = link;
  }
  const gm::Model m = b.finalize();
  const gm::PointRef ee{6, Eigen::Vector3d(0.5, 0, 0), Eigen::Matrix3d::Identity()};
  gd::GraspGeometry g;
  g.p_TE_T_m = Eigen::Vector3d(0, 0, 0.3);
  const gc::CoordinationModel cm(m, ee, {5.0, Eigen::Vector3d(1, 1, 1).asDiagonal()}, g);
  gc::CoordinationData data(cm);
  gc::CoordinationReference ref;
  ref.path = quartic(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1.0);
  const gc::CoordinationResult r = gc::coordinationControl(cm, {}, ref, data, m.zeroState(), 0.0);
  EXPECT_EQ(r.status, gc::ControlStatus::kSingularJacobian);
  EXPECT_EQ(data.u, Eigen::VectorXd::Zero(cm.nv()));
  EXPECT_STREQ(gc::toString(r.status), "singular jacobian");
}

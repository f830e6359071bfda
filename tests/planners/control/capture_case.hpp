// Test fixtures of grapple_control: the capture-instant state of a 7-DOF scenario (detumble.md
// §5) with the target rigidly held, and an RK4 integrator of the true combined system.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "grapple/control/combined_model.hpp"
#include "grapple/control/from_scenario.hpp"
#include "grapple/detumble/euler.hpp"
#include "grapple/detumble/from_scenario.hpp"
#include "grapple/detumble/workspace.hpp"
#include "grapple/model/model.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::control::testing {

// The capture instant of a scenario's detumble.capture_state: base attitude and rate from the
// paper, target attitude and Euler rates from the paper, joints from a pose IK (base held) that
// puts the end-effector frame on the grasp frame (end-effector point kept where the scenario's
// initial joints put it relative to the base, the target placed to match), the end-effector moving with the grasp
// point, and the base velocity and joint rates chosen so that the true combined system has zero
// linear momentum (minimum-norm solution of those 9 equations in 3 + nj unknowns).
struct CaptureCase {
  scenario::Scenario sc;
  std::shared_ptr<const model::Model> robot;
  model::PointRef ee;
  model::State state;  // robot coordinates, consistent with the rigid grasp
  detumble::GraspGeometry grasp;
  Eigen::Vector3d phi_s_rad, phi_dot_s_rad_s;
  double ik_error = 0.0;
};

// paper_base_attitude false: the base keeps the scenario's initial attitude (the paper's rate is
// still used). For the lower mass ratio case the paper's capture quaternion with our grasp
// orientation (grasp frame turned 180 deg about x, our choice) puts the grasp frame out of reach
// (the continuation ends with joint 6 near its limit and the elbow stretched, IK error 0.09).
inline CaptureCase makeCaptureCase(const std::string& file, bool paper_base_attitude = true) {
  CaptureCase c;
  c.sc = scenario::loadScenario(std::string(GRAPPLE_SOURCE_DIR "/scenarios/") + file);
  const scenario::CaptureState& cs = c.sc.detumble.capture_state.value();
  c.robot = c.sc.robot.model;
  c.ee = c.sc.robot.endEffector();
  const model::Model& m = *c.robot;
  model::Data d(m);
  c.state = c.sc.robot.initialState();
  c.state.w_B_I = cs.w_B_I_rad_s;
  c.phi_s_rad = cs.euler_zyx_rad;
  c.phi_dot_s_rad_s = cs.euler_rates_rad_s;
  const Eigen::Matrix3d R_IT = detumble::rotationZyx(c.phi_s_rad);
  Eigen::Isometry3d X_IG = Eigen::Isometry3d::Identity();
  X_IG.linear() = R_IT * c.sc.target.q_TG.normalized().toRotationMatrix();
  model::IkOptions ik;
  ik.tolerance_m = 1e-12;
  ik.tolerance_rad = 1e-12;
  ik.max_iterations = 500;
  // Continuation from the scenario's initial configuration (base attitude q_IB0): the base is
  // turned to the capture attitude in small steps, the end-effector point kept where the initial
  // joints put it relative to the base and its frame turned from the initial one onto the grasp
  // frame, each IK warm-started from the previous one (one IK from the initial joints does not
  // converge for the heavy case's large attitude change).
  const model::State s0 = c.sc.robot.initialState();
  model::forwardKinematics(m, d, s0);
  const Eigen::Isometry3d X_IE0 = model::pointPose(m, d, c.ee);
  const Eigen::Vector3d p_BE_B = s0.q_IB.conjugate() * (X_IE0.translation() - s0.p_B_I);
  const Eigen::Quaterniond q_E0(X_IE0.linear()), q_G(X_IG.linear());
  const int n_steps = 20;
  const Eigen::Quaterniond q_IB_capture = paper_base_attitude ? cs.q_IB.normalized() : s0.q_IB;
  for (int k = 1; k <= n_steps; ++k) {
    const double f = double(k) / n_steps;
    c.state.q_IB = s0.q_IB.slerp(f, q_IB_capture).normalized();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = q_E0.slerp(f, q_G).toRotationMatrix();
    X.translation() = c.state.p_B_I + c.state.q_IB * p_BE_B;
    c.ik_error = model::inverseKinematicsPose(m, d, c.state, c.ee, X, ik).error;
    if (k == n_steps) X_IG.translation() = X.translation();
  }
  const Eigen::Vector3d p_T_I = X_IG.translation() - R_IT * c.sc.target.p_TG_T_m;
  // The grasp as measured on the robot (exact for this state).
  c.grasp = detumble::graspFromRobot(m, c.ee, c.state, p_T_I, c.phi_s_rad);

  // Velocities: the target turns about its fixed CoM; the end-effector moves with it.
  const Eigen::Vector3d w_T_I = scenario::angularVelocityFromEulerRates(c.phi_s_rad, c.phi_dot_s_rad_s);
  model::Vector6d x_e_dot;
  x_e_dot.head<3>() = w_T_I.cross(R_IT * c.grasp.p_TE_T_m);
  x_e_dot.tail<3>() = w_T_I;
  const model::Model truth = combinedModel(m, c.ee, targetTruth(c.sc), c.grasp);
  model::Data dt(truth);
  model::crba(truth, dt, c.state);
  Eigen::MatrixXd J(6, truth.nv());
  model::pointJacobian(truth, dt, c.ee, J);
  const int nj = m.nj();
  Eigen::MatrixXd A(9, 3 + nj);
  Eigen::VectorXd rhs(9);
  A.topLeftCorner(6, 3) = J.leftCols(3);
  A.topRightCorner(6, nj) = J.rightCols(nj);
  rhs.head<6>() = x_e_dot - J.middleCols(3, 3) * c.state.w_B_I;
  A.bottomLeftCorner(3, 3) = dt.H.topLeftCorner(3, 3);
  A.bottomRightCorner(3, nj) = dt.H.topRightCorner(3, nj);
  rhs.tail<3>() = -dt.H.block(0, 3, 3, 3) * c.state.w_B_I;
  const Eigen::VectorXd x = A.completeOrthogonalDecomposition().solve(rhs);
  c.state.v_B_I = x.head<3>();
  c.state.theta_dot_rad_s = x.tail(nj);
  return c;
}

// d/dt of the state for generalized accelerations phi_ddot.
struct StateDot {
  Eigen::Vector3d v, w;  // base
  Eigen::VectorXd theta_dot;
  model::Vector6d a_base;
  Eigen::VectorXd theta_ddot;
};

inline model::State advance(const model::State& s, const StateDot& k, double h) {
  model::State r = s;
  r.p_B_I = s.p_B_I + h * k.v;
  // Rotation by w (in I) over h, applied on the left (w in I).
  const double angle = (h * k.w).norm();
  if (angle > 0.0)
    r.q_IB = (Eigen::Quaterniond(Eigen::AngleAxisd(angle, k.w.normalized())) * s.q_IB).normalized();
  r.v_B_I = s.v_B_I + h * k.a_base.head<3>();
  r.w_B_I = s.w_B_I + h * k.a_base.tail<3>();
  r.theta_rad = s.theta_rad + h * k.theta_dot;
  r.theta_dot_rad_s = s.theta_dot_rad_s + h * k.theta_ddot;
  return r;
}

// One RK4 step of the true system under a constant generalized force u (zero-order hold). The
// attitude stage increments are rotations (exact for constant w within a stage).
class Rk4 {
 public:
  explicit Rk4(const model::Model& m) : m_(m), d_(m) {}
  bool step(model::State& s, const Eigen::VectorXd& u, double h) {
    StateDot k[4];
    model::State x = s;
    const double c[4] = {0.0, 0.5, 0.5, 1.0};
    for (int i = 0; i < 4; ++i) {
      if (i > 0) x = advance(s, k[i - 1], c[i] * h);
      if (!model::forwardDynamics(m_, d_, x, u)) return false;
      k[i].v = x.v_B_I;
      k[i].w = x.w_B_I;
      k[i].theta_dot = x.theta_dot_rad_s;
      k[i].a_base = d_.phi_ddot.head<6>();
      k[i].theta_ddot = d_.phi_ddot.tail(m_.nj());
    }
    StateDot avg;
    avg.v = (k[0].v + 2 * k[1].v + 2 * k[2].v + k[3].v) / 6.0;
    avg.w = (k[0].w + 2 * k[1].w + 2 * k[2].w + k[3].w) / 6.0;
    avg.theta_dot = (k[0].theta_dot + 2 * k[1].theta_dot + 2 * k[2].theta_dot + k[3].theta_dot) / 6.0;
    avg.a_base = (k[0].a_base + 2 * k[1].a_base + 2 * k[2].a_base + k[3].a_base) / 6.0;
    avg.theta_ddot = (k[0].theta_ddot + 2 * k[1].theta_ddot + 2 * k[2].theta_ddot + k[3].theta_ddot) / 6.0;
    s = advance(s, avg, h);
    return true;
  }

 private:
  const model::Model& m_;
  model::Data d_;
};

}  // namespace grapple::control::testing

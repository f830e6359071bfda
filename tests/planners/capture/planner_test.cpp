// The capture planner on the scenarios of capture.md §5 and on constructed cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "grapple/capture/from_scenario.hpp"
#include "grapple/capture/iem_gradient.hpp"
#include "grapple/capture/planner.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::capture {
namespace {

constexpr double kDeg = M_PI / 180.0;

scenario::Scenario load(const char* name) {
  return scenario::loadScenario(std::string(GRAPPLE_SOURCE_DIR "/scenarios/") + name);
}

void print(const char* label, const RunResult& r) {
  std::printf("%s: status %s, q [", label, statusName(r.status));
  for (int j = 0; j < r.capture_q_rad.size(); ++j) std::printf(" %.2f", r.capture_q_rad[j] / kDeg);
  std::printf(" ] deg, M_ie %.4f kg, F %.1f N, v0 %.4f m/s, ee err %.3g m / %.3g deg, track %.3g m, "
              "margin %.2f deg, null dist %.3g m\n",
              r.iem_kg, r.fmax_n, r.v0_m_s, r.final_ee_error_m, r.final_ee_angle_error_rad / kDeg,
              r.max_tracking_error_m, r.min_joint_margin_rad / kDeg, r.max_null_disturbance_m);
}

TEST(Planner, Zhang3dofReproducesPaper) {
  const scenario::Scenario sc = load("zhang3dof.yaml");
  const Problem p = problemFromScenario(sc);
  const PlanResult r = plan(p);
  print("optimized", r.optimized);
  print("baseline ", r.baseline);
  ASSERT_EQ(r.optimized.status, Status::kOk) << r.optimized.message;
  ASSERT_EQ(r.baseline.status, Status::kOk) << r.baseline.message;
  EXPECT_TRUE(r.planar);
  EXPECT_EQ(r.task_rows, 2);
  // capture.md §5: one full turn in 180 s, so the capture point is back at [2.5, 1.6, 0].
  EXPECT_LT((r.grasp_pose_I.translation() - Eigen::Vector3d(2.5, 1.6, 0)).norm(), 1e-9);
  EXPECT_LT(r.optimized.final_ee_error_m, 1e-3);
  EXPECT_LT(r.baseline.final_ee_error_m, 1e-3);
  const double iem_red = 1.0 - r.optimized.iem_kg / r.baseline.iem_kg;
  const double f_red = 1.0 - r.optimized.fmax_n / r.baseline.fmax_n;
  std::printf("IEM reduction %.1f %% (paper 77.5), force reduction %.1f %% (paper 57.9)\n", 100 * iem_red, 100 * f_red);
  EXPECT_GE(iem_red, 0.75);
  EXPECT_GE(f_red, 0.55);
  // capture.md §5 "tried here": baseline near [-2.5, 90.5, -86.2] deg, M_ie ~ 5.8 kg; the
  // self-motion minimum ~1.24 kg near [-17, 87, 17] deg (tolerances: a few degrees, 3 %).
  EXPECT_NEAR(r.baseline.iem_kg, 5.8, 0.2);
  EXPECT_NEAR(r.optimized.iem_kg, 1.24, 0.04);
  const Eigen::Vector3d qb = r.baseline.capture_q_rad / kDeg, qo = r.optimized.capture_q_rad / kDeg;
  EXPECT_LT((qb - Eigen::Vector3d(-2.5, 90.5, -86.2)).cwiseAbs().maxCoeff(), 3.0) << qb.transpose();
  EXPECT_LT((qo - Eigen::Vector3d(-17, 87, 17)).cwiseAbs().maxCoeff(), 5.0) << qo.transpose();
  EXPECT_GT(r.optimized.min_joint_margin_rad, 0.0);
  EXPECT_GT(r.baseline.min_joint_margin_rad, 0.0);
  // v0 from the planned final velocity: the approach speed relative to the grasp point.
  // (the 1e-4 allows the error feedback in the last step)
  EXPECT_NEAR(r.optimized.v0_m_s, 0.2, 1e-4);
  EXPECT_NEAR(r.baseline.v0_m_s, 0.2, 1e-4);
  // The trajectory is sampled at the plan rate and densely over the final approach, and ends
  // at the capture configuration.
  const Trajectory& tr = r.optimized.trajectory;
  ASSERT_GE(tr.t_s.size(), 181u);
  EXPECT_DOUBLE_EQ(tr.t_s.front(), 0.0);
  EXPECT_NEAR(tr.t_s.back(), 180.0, 1e-9);
  EXPECT_LT((tr.q_rad.rightCols<1>() - r.optimized.capture_q_rad).norm(), 1e-15);
  EXPECT_LT((tr.q_rad.leftCols<1>() - p.robot.theta_rad).norm(), 1e-15);
}

// Gain 0 and gain > 0 track the path to round-off, and the null-space increment alone moves
// the end-effector by less than 1e-6 m per step (measured by forward kinematics, not assumed).
TEST(Planner, NullSpaceDoesNotDisturbTheTask) {
  for (const char* file : {"zhang3dof.yaml", "wang7dof-20.yaml"}) {
    const scenario::Scenario sc = load(file);
    Problem p = problemFromScenario(sc);
    p.task = TaskMode::kPosition;
    Planner planner(p.model);
    for (double rho : {0.0, 0.03, 0.3}) {
      const RunResult r = planner.run(p, rho, /*measure_null_disturbance=*/true);
      print(file, r);
      EXPECT_EQ(r.status, Status::kOk) << r.message;
      EXPECT_LT(r.max_tracking_error_m, 1e-5) << file << " rho " << rho;
      EXPECT_LT(r.final_ee_error_m, 1e-5) << file << " rho " << rho;
      EXPECT_LT(r.max_null_disturbance_m, 1e-6) << file << " rho " << rho;
      if (rho == 0.0) {
        EXPECT_EQ(r.max_null_disturbance_m, 0.0);
      } else {
        EXPECT_GT(r.max_null_disturbance_m, 0.0);  // the term is active
      }
    }
  }
}

// The finite-difference gradient gives the same plan as the analytic one.
TEST(Planner, GradientMethodsAgreeOnThePlan) {
  const scenario::Scenario sc = load("zhang3dof.yaml");
  const Problem p = problemFromScenario(sc);
  PlannerOptions fd;
  fd.gradient = GradientMethod::kCentralDifference;
  const RunResult a = Planner(p.model).run(p, p.gain_rho);
  const RunResult b = Planner(p.model, fd).run(p, p.gain_rho);
  EXPECT_LT((a.capture_q_rad - b.capture_q_rad).norm(), 1e-5);
  EXPECT_NEAR(a.iem_kg, b.iem_kg, 1e-6);
}

// A limit between the start and the IEM optimum: the optimized run stops at the limit
// (never beyond it), still tracks the path, and still lowers the IEM.
TEST(Planner, JointLimitsAreNeverLeft) {
  scenario::Scenario sc = load("zhang3dof.yaml");
  Problem p = problemFromScenario(sc);
  p.upper_rad[2] = -30.0 * kDeg;  // optimum is near +17 deg; the baseline ends near -86 deg
  Planner planner(p.model);
  const RunResult r = planner.run(p, p.gain_rho);
  const RunResult b = planner.run(p, 0.0);
  print("limited  ", r);
  EXPECT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_GE(r.min_joint_margin_rad, 0.0);
  EXPECT_LE(r.trajectory.q_rad.row(2).maxCoeff(), p.upper_rad[2]);
  EXPECT_GT(r.capture_q_rad[2], p.upper_rad[2] - 12.0 * kDeg);  // pushed up against the barrier
  EXPECT_LT(r.final_ee_error_m, 1e-3);
  EXPECT_LT(r.iem_kg, b.iem_kg);
  // A task that needs a joint beyond its limit: held there, reported, no crash.
  Problem q = problemFromScenario(sc);
  q.lower_rad[1] = 120.0 * kDeg;  // theta2 must fall to ~90 deg
  const RunResult c = planner.run(q, 0.0);
  EXPECT_EQ(c.status, Status::kJointLimit);
  EXPECT_GE(c.trajectory.q_rad.row(1).minCoeff(), q.lower_rad[1]);
}

// The scenario's gain (0.03, the zhang3dof value) is too small for this robot in 23.6 s: the
// IEM gradient is ~10x smaller (24 kg target). rho = 3 reaches the joint-limit barrier
// (docs/capture.md has the gain sweep).
TEST(Planner, Wang7dofPositionTask) {
  const scenario::Scenario sc = load("wang7dof-20.yaml");
  Problem p = problemFromScenario(sc);
  p.task = TaskMode::kPosition;
  p.gain_rho = 3.0;
  const PlanResult r = plan(p);
  print("wang pos opt ", r.optimized);
  print("wang pos base", r.baseline);
  ASSERT_EQ(r.optimized.status, Status::kOk) << r.optimized.message;
  ASSERT_EQ(r.baseline.status, Status::kOk) << r.baseline.message;
  EXPECT_FALSE(r.planar);
  EXPECT_EQ(r.redundancy, 4);
  const double red = 1.0 - r.optimized.iem_kg / r.baseline.iem_kg;
  std::printf("wang7dof position: IEM reduction %.1f %%, force reduction %.1f %%\n", 100 * red,
              100 * (1.0 - r.optimized.fmax_n / r.baseline.fmax_n));
  EXPECT_GE(red, 0.5);
  EXPECT_LT(r.optimized.final_ee_error_m, 1e-3);
  EXPECT_LT(r.baseline.final_ee_error_m, 1e-3);
  EXPECT_GT(r.optimized.min_joint_margin_rad, 0.0);
}

// The published plan is what the controller interpolates (quintic Hermite through q, qd, qdd):
// its rates must agree with its angles. Between two consecutive samples the mean of their rates
// is the angles' difference quotient up to the curvature of the motion. The null-space IEM
// descent of wang7dof-20 moves joint 1 at 1 rad/s around t = 14.7 s (sub-stepped); the plan
// once published there the rate resolved for the whole step, 1.5 rad/s below the motion, and
// the controller's joint torques swung to 370 N m at 10 Hz. Now every cut step is a sample and
// its rate is the motion's.
TEST(Planner, PublishedRatesAgreeWithTheAngles) {
  for (const char* file : {"wang7dof-20.yaml", "zhang3dof.yaml", "zhang7dof.yaml"}) {
    const scenario::Scenario sc = load(file);
    const PlanResult r = plan(problemFromScenario(sc));
    ASSERT_EQ(r.optimized.status, Status::kOk) << file << ": " << r.optimized.message;
    const Trajectory& tr = r.optimized.trajectory;
    double worst = 0.0, worst_t = 0.0, fastest = 0.0;
    for (std::size_t i = 0; i + 1 < tr.t_s.size(); ++i) {
      const double dt = tr.t_s[i + 1] - tr.t_s[i];
      ASSERT_GT(dt, 0.0) << file;
      const Eigen::VectorXd fd = (tr.q_rad.col(static_cast<int>(i) + 1) - tr.q_rad.col(static_cast<int>(i))) / dt;
      const Eigen::VectorXd mean = 0.5 * (tr.qd_rad_s.col(static_cast<int>(i)) + tr.qd_rad_s.col(static_cast<int>(i) + 1));
      fastest = std::max(fastest, fd.lpNorm<Eigen::Infinity>());
      const double e = (fd - mean).lpNorm<Eigen::Infinity>();
      if (e > worst) {
        worst = e;
        worst_t = tr.t_s[i];
      }
    }
    std::printf("%s: %zu samples, fastest joint %.3f rad/s, worst |dq/dt - mean qd| %.3g rad/s at %.2f s\n", file,
                tr.t_s.size(), fastest, worst, worst_t);
    EXPECT_LT(worst, 0.1) << file << " at t = " << worst_t;  // was 1.5 rad/s on wang7dof-20
  }
}

TEST(Planner, Wang7dofPoseTask) {
  const scenario::Scenario sc = load("wang7dof-20.yaml");
  for (double rho : {0.03, 3.0}) {  // the scenario's gain, and the one proposed for this robot
    Problem p = problemFromScenario(sc);
    p.task = TaskMode::kPose;
    p.gain_rho = rho;
    const PlanResult r = plan(p);
    print("wang pose opt ", r.optimized);
    print("wang pose base", r.baseline);
    ASSERT_EQ(r.optimized.status, Status::kOk) << r.optimized.message;
    ASSERT_EQ(r.baseline.status, Status::kOk) << r.baseline.message;
    EXPECT_EQ(r.redundancy, 1);
    EXPECT_LT(r.optimized.final_ee_angle_error_rad, 1.0 * kDeg);
    EXPECT_LT(r.baseline.final_ee_angle_error_rad, 1.0 * kDeg);
    EXPECT_LT(r.optimized.final_ee_error_m, 1e-3);
    EXPECT_GT(r.optimized.min_joint_margin_rad, 0.0);
    const double red = 1.0 - r.optimized.iem_kg / r.baseline.iem_kg;
    std::printf("wang7dof pose rho %g: IEM reduction %.1f %%, force reduction %.1f %%\n", rho, 100 * red,
                100 * (1.0 - r.optimized.fmax_n / r.baseline.fmax_n));
    EXPECT_GE(red, 0.0);
  }
}

}  // namespace
}  // namespace grapple::capture

namespace grapple::capture {
namespace {

// Planar pose task: 2 positions + the rotation about the joint axis = 3 rows, no redundancy;
// at tc the target is back at its initial attitude, so the tool (link 3) must point along +x.
TEST(Planner, Zhang3dofPlanarPoseTask) {
  const scenario::Scenario sc = load("zhang3dof.yaml");
  Problem p = problemFromScenario(sc);
  p.task = TaskMode::kPose;
  const PlanResult r = plan(p);
  print("planar pose", r.optimized);
  ASSERT_EQ(r.optimized.status, Status::kOk) << r.optimized.message;
  EXPECT_TRUE(r.planar);
  EXPECT_EQ(r.task_rows, 3);
  EXPECT_EQ(r.redundancy, 0);
  EXPECT_LT(r.optimized.final_ee_error_m, 1e-3);
  EXPECT_LT(r.optimized.final_ee_angle_error_rad, 1.0 * kDeg);
  const Eigen::Vector3d& q = r.optimized.capture_q_rad;
  const double base_yaw = Eigen::AngleAxisd(r.optimized.capture_state.q_IB).angle();
  EXPECT_NEAR(q.sum() + base_yaw * (r.optimized.capture_state.q_IB.z() >= 0 ? 1 : -1), 0.0, 1.0 * kDeg);
  // That is (nearly, the base turned ~1 deg) Table 3's [0, 90, -90] deg row: M_ie 5.817 kg.
  EXPECT_NEAR(r.optimized.iem_kg, 5.817, 0.06);
  // No redundancy: the gain changes nothing.
  EXPECT_NEAR(r.optimized.iem_kg, r.baseline.iem_kg, 1e-9);
}

}  // namespace
}  // namespace grapple::capture

namespace grapple::capture {
namespace {

// The base moves as momentum conservation requires, checked with independent quantities of the
// model: the momentum of the capture state (summed body by body) equals the initial one, and
// the system CoM moves on the straight line P / m t (fixed for zero momentum). With non-zero
// momentum the drift term of eq. 29 is exercised: the path is still tracked.
TEST(Planner, BaseMotionConservesMomentum) {
  for (const char* file : {"zhang3dof.yaml", "wang7dof-20.yaml"}) {
    for (bool drifting : {false, true}) {
      const scenario::Scenario sc = load(file);
      Problem p = problemFromScenario(sc);
      p.task = TaskMode::kPosition;
      p.hold_base_attitude = false;  // the free-floating base: all momentum conserved
      if (drifting) {
        p.robot.v_B_I = Eigen::Vector3d(0.002, -0.001, sc.robot.model->nj() == 3 ? 0.0 : 0.001);
        p.robot.w_B_I = Eigen::Vector3d(0.0, 0.0, 0.001);
      }
      const model::Model& m = *p.model;
      model::Data d(m);
      const model::Momentum h0 = model::momentum(m, d, p.robot);
      const Eigen::Vector3d com0 = model::centerOfMass(m, d, p.robot);
      const RunResult r = Planner(p.model).run(p, 0.3);
      ASSERT_EQ(r.status, Status::kOk) << file << ": " << r.message;
      EXPECT_LT(r.final_ee_error_m, 1e-5) << file;
      const model::Momentum h1 = model::momentum(m, d, r.capture_state);
      EXPECT_LT((h1.P_I - h0.P_I).norm(), 1e-9 * std::max(1.0, h0.P_I.norm())) << file;
      EXPECT_LT((h1.L_I - h0.L_I).norm(), 1e-9 * std::max(1.0, h0.L_I.norm())) << file;
      const Eigen::Vector3d com1 = model::centerOfMass(m, d, r.capture_state);
      const Eigen::Vector3d expect = com0 + h0.P_I / m.totalMass_kg() * (p.capture_time_s - p.start_time_s);
      std::printf("%s drifting %d: CoM error %.3g m over %.1f s\n", file, drifting, (com1 - expect).norm(),
                  p.capture_time_s - p.start_time_s);
      EXPECT_LT((com1 - expect).norm(), 1e-4) << file;  // forward Euler on the base: first order
    }
  }
}

}  // namespace
}  // namespace grapple::capture

namespace grapple::capture {
namespace {

// A target out of reach: a reported status (inaccurate / joint-limit / numerical), no crash,
// and no joint outside its limits.
TEST(Planner, UnreachableTargetIsReported) {
  const scenario::Scenario sc = load("zhang3dof.yaml");
  Problem p = problemFromScenario(sc);
  p.target.p_T_I_m += Eigen::Vector3d(5.0, 0.0, 0.0);  // ~6 m away, the arm reaches 3.5 m
  const PlanResult r = plan(p);
  print("unreachable", r.optimized);
  EXPECT_NE(r.optimized.status, Status::kOk);
  EXPECT_NE(r.baseline.status, Status::kOk);
  if (r.optimized.status != Status::kNumerical) {
    EXPECT_GT(r.optimized.final_ee_error_m, 1.0);
    EXPECT_GE(r.optimized.min_joint_margin_rad, 0.0);
  }
  // And a problem that makes no sense is a status too.
  Problem bad = problemFromScenario(sc);
  bad.capture_time_s = -1.0;
  EXPECT_EQ(plan(bad).status, Status::kBadProblem);
}

}  // namespace
}  // namespace grapple::capture

namespace grapple::capture {
namespace {

// capture.md §5's impact: the end-effector at 0.2 m/s along u_n in I, v0 = 0.2 + 0.15 m w_tz.
// The planner's v0 comes from its planned final velocity; here it must equal that formula,
// and the force the exact peak at (M_ie, v0). The reductions do not depend on the choice.
TEST(Planner, InertialApproachVelocityGivesCaptureMdV0) {
  const scenario::Scenario sc = load("zhang3dof.yaml");
  const Problem p = problemFromScenario(sc);
  PlannerOptions o;
  o.approach_velocity = ApproachVelocity::kInertial;
  const PlanResult r = plan(p, o);
  print("inertial approach", r.optimized);
  ASSERT_EQ(r.optimized.status, Status::kOk) << r.optimized.message;
  const double w_tz = 2.0 * kDeg;
  EXPECT_NEAR(r.optimized.v0_m_s, 0.2 + 0.15 * w_tz, 1e-4);
  EXPECT_NEAR(r.baseline.v0_m_s, 0.2 + 0.15 * w_tz, 1e-4);
  EXPECT_NEAR(r.optimized.fmax_n,
              contact::peakForceExact(p.contact_law, r.optimized.iem_kg, r.optimized.v0_m_s).force_n, 1e-9);
  const PlanResult rel = plan(p);
  EXPECT_NEAR(r.optimized.iem_kg, rel.optimized.iem_kg, 0.01);  // same end point, ~same configuration
  EXPECT_GE(1.0 - r.optimized.fmax_n / r.baseline.fmax_n, 0.55);
  std::printf("inertial approach: F %.1f / %.1f N (relative: %.1f / %.1f N)\n", r.optimized.fmax_n,
              r.baseline.fmax_n, rel.optimized.fmax_n, rel.baseline.fmax_n);
}

}  // namespace
// capture.base hold_attitude: the plan keeps the base attitude (its actuators hold it) and
// only the linear momentum is conserved. Checked independently of the planner's integration:
// the model's momentum of the planned capture state (our momentum(), body by body) has the
// initial linear momentum, the base attitude is the initial one, the tip sphere's surface is at
// the grasp point; and the same problem with a free base does turn the base.
TEST(Planner, HeldBaseAttitudeKeepsTheAttitudeAndTheLinearMomentum) {
  const scenario::Scenario sc = load("wang7dof-20.yaml");
  ASSERT_TRUE(sc.capture.base_attitude_held);
  Problem p = problemFromScenario(sc);
  ASSERT_TRUE(p.hold_base_attitude);
  const PlanResult held = plan(p);
  print("held ", held.optimized);
  ASSERT_EQ(held.optimized.status, Status::kOk) << held.optimized.message;
  const model::State& c = held.optimized.capture_state;
  EXPECT_LT(c.w_B_I.norm(), 1e-15);
  EXPECT_LT(c.q_IB.angularDistance(p.robot.q_IB), 1e-12);
  model::Data d(*p.model);
  const model::Momentum h0 = model::momentum(*p.model, d, p.robot);
  const model::Momentum h = model::momentum(*p.model, d, c);
  EXPECT_LT((h.P_I - h0.P_I).norm(), 1e-9);
  EXPECT_GT(h.L_I.norm(), 1e-3) << "the actuators hold the attitude: angular momentum is not conserved";
  model::forwardKinematics(*p.model, d, c);
  const Eigen::Vector3d centre = model::pointPose(*p.model, d, p.end_effector).translation();
  const Eigen::Vector3d surface = centre + p.tip_radius_m * held.u_n_I;
  EXPECT_LT((surface - held.grasp_pose_I.translation()).norm(), 1e-3);
  p.hold_base_attitude = false;
  const PlanResult free = plan(p);
  ASSERT_EQ(free.optimized.status, Status::kOk) << free.optimized.message;
  EXPECT_GT(free.optimized.capture_state.q_IB.angularDistance(p.robot.q_IB), 1e-3);
}

}  // namespace grapple::capture

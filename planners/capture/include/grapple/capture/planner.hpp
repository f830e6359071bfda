#pragma once
// grapple::capture: the capture planner core (capture.md §4, issue 5). No DDS inside.
//
// Given the robot (Model), its current state and momentum, the target's estimated state and
// mass properties and the capture settings, it
//  1. predicts the grasp frame at the capture time by propagating the target's torque-free
//     motion (target_motion.hpp);
//  2. builds the straight-line approach path (path.hpp) ending at the grasp point (the tip
//     sphere's centre one radius out along -u_n, so its surface touches there) with the
//     grasp point's velocity plus the approach speed along the contact normal (or, by option,
//     the approach speed alone: capture.md §5);
//  3. resolves it with the generalized Jacobian (eq. 29) and the null-space IEM descent:
//       theta_dot = J_f^+ (x_d_dot - drift + K_p (x_d - x_e)) + rho (E - J_f^+ J_f)(-grad g)
//     (capture.md §4; g = M_ie plus a joint-limit barrier), integrating the joints and the
//     base (whose twist momentum conservation fixes) with forward Euler at options.rate_hz;
//  4. predicts the impact at the capture configuration: M_ie (estimated target) and the exact
//     peak force of the reduced model (contact::peakForceExact) with v0 = u_n . (v_e - v_tp)
//     from the planned end-effector velocity at tc;
// for the requested gain and for the baseline (gain 0) on the same path.
//
// Options (settings), Problem (the question) and Result (the answer) are apart (style.md 8).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "grapple/capture/path.hpp"
#include "grapple/capture/target_motion.hpp"
#include "grapple/contact/contact_law.hpp"
#include "grapple/model/model.hpp"

namespace grapple::capture {

enum class TaskMode { kPosition, kPose };
// Which Cartesian rows make the task: kAuto detects a planar robot (all joint axes parallel,
// no out-of-plane base motion) and then keeps the in-plane rows only (2 for position, 3 for
// pose: 2 positions + the rotation about the axis); kFull always uses 3 or 6 rows.
enum class TaskRows { kAuto, kFull, kPlanar };
enum class GradientMethod { kAnalytic, kCentralDifference };
// End-effector velocity at first touch: v_G + s u_n (moves with the grasp point, relative normal
// velocity v0 = s; the default), or s u_n in I (capture.md §5's case: v0 = s - u_n . v_tp).
enum class ApproachVelocity { kRelativeToGraspPoint, kInertial };

struct PlannerOptions {
  double rate_hz = 100.0;               // integration rate of the resolution loop
  double feedback_per_step = 1.0;       // fraction of the end-effector error removed per step (K_p dt)
  double approach_distance_m = 0.05;    // d_a of the final approach segment (path.hpp)
  ApproachVelocity approach_velocity = ApproachVelocity::kRelativeToGraspPoint;
  double max_null_step_rad = 5e-4;      // cap on |null-space increment|_inf per (sub-)step
  int max_substeps = 32;                // a step whose null-space increment exceeds the cap is
                                        // cut into up to this many sub-steps
  double max_joint_step_rad = 0.05;     // cap on |joint increment|_inf per (sub-)step (singular J)
  double limit_margin_rad = 5.0 * M_PI / 180.0;   // joint-limit barrier acts inside this margin
  double limit_weight_kg = 20.0;        // barrier w (margin - d)^2 / margin^2 per joint [kg]
  double limit_guard_rad = 1e-6;        // a step never brings a joint closer than this to a limit
  double pinv_damping = 1e-9;           // lambda of J^T (J J^T + lambda^2 E)^-1
  GradientMethod gradient = GradientMethod::kAnalytic;
  double fd_step_rad = 1e-6;            // central-difference step
  double target_max_step_s = 0.01;      // target propagation RK4 step bound
  double success_tolerance_m = 1e-3;    // final and path end-effector error for Status::kOk
  // Re-planning bounds (used by the participant, grapple-capture-planner):
  double replan_ee_error_m = 0.02;      // |x_e - planned x_e| beyond this triggers a re-plan
  double replan_target_error_m = 0.02;  // |observed - predicted grasp point| beyond this too
  double replan_min_interval_s = 1.0;   // never re-plan more often (overridden by plan_rate_hz)
};

// The planner's model of the target (the estimate of mission.md).
struct TargetModel {
  double mass_kg = 1.0;
  Eigen::Matrix3d I_T_kgm2 = Eigen::Matrix3d::Identity();  // about the CoM, in T
  Eigen::Vector3d p_TG_T_m = Eigen::Vector3d::Zero();      // grasp point from the CoM, in T (r_tp)
  Eigen::Vector3d u_n_T = Eigen::Vector3d::UnitX();        // contact normal into the target, in T
  Eigen::Quaterniond q_TG = Eigen::Quaterniond::Identity();  // grasp frame in T
};

struct Problem {
  std::shared_ptr<const model::Model> model;
  model::PointRef end_effector;
  Eigen::VectorXd lower_rad, upper_rad;  // effective joint limits (nj)
  model::State robot;                    // current robot state (its momentum is conserved)
  double start_time_s = 0.0;             // time of `robot`
  TargetMotionState target;              // estimated target state (its own time stamp)
  TargetModel target_model;
  contact::ContactLaw contact_law;
  double capture_time_s = 0.0;           // absolute time of first touch (> start_time_s)
  TaskMode task = TaskMode::kPosition;
  // The baseline run (gain 0, same path) with this task instead of `task` (empty: `task`): an
  // optimized position task measured against the pose-task pseudo-inverse, as in Zhang's
  // Table 7.
  std::optional<TaskMode> baseline_task;
  TaskRows rows = TaskRows::kAuto;
  double gain_rho = 0.03;                // [kg^-1 rad^2/s]; 0: plain pseudo-inverse
  double approach_speed_m_s = 0.2;       // relative normal speed at first touch
  // The force-limited approach (issue 15): set, plan() flies the largest approach speed whose
  // predicted peak force (the optimized run's fmax_n: contact::peakForceExact with the IEM at
  // its capture configuration) stays within this limit [N], and approach_speed_m_s is only an
  // upper bound on it (+inf: none). PlanResult::approach_speed_m_s says what was chosen.
  std::optional<double> max_contact_force_n;
  // Radius of the tip sphere centred on end_effector: the path ends with the centre one radius
  // out of the target along -u_n, so the sphere's surface touches the grasp point at
  // capture_time_s. 0: the end-effector point itself touches (the paper's point contact).
  double tip_radius_m = 0.0;
  // The base during the approach: free (the paper's free-floating robot, eq. 29: its twist is
  // what momentum conservation gives) or its attitude held by its own actuators (translation
  // still free: only linear momentum is conserved). The impact itself is predicted with the
  // base free either way (eq. 4: no actuator reacts within the ~1 ms of the impact).
  bool hold_base_attitude = false;
  double sample_rate_hz = 1.0;           // output samples (the final approach: every step)
};

enum class Status {
  kOk,            // the end-effector ends within success_tolerance_m (and 1 deg for pose)
  kInaccurate,    // it ends farther, or left the path by more than that (unreachable, singular)
  kJointLimit,    // the task needed a joint beyond its limit; the joint was held there
  kNumerical,     // a non-finite value or a singular inertia; the run stopped early
  kBadProblem,    // the problem is inconsistent (sizes, times, v0 <= 0)
};
const char* statusName(Status s);

struct Trajectory {
  std::vector<double> t_s;                 // N sample times (absolute) [s]
  Eigen::MatrixXd q_rad, qd_rad_s, qdd_rad_s2;  // nj x N
};

// One resolved run (one gain).
struct RunResult {
  Status status = Status::kOk;
  std::string message;
  double gain_rho = 0.0;
  Trajectory trajectory;
  model::State capture_state;       // robot at tc (base pose and velocity included)
  Eigen::VectorXd capture_q_rad;
  double m_e_kg = 0.0;              // effective mass along u_n at capture (eq. 4)
  double iem_kg = 0.0;              // M_ie at capture (eq. 14), estimated target
  double v0_m_s = 0.0;              // u_n . (v_e - v_tp) at capture
  double fmax_n = 0.0;              // exact reduced-model peak (contact::peakForceExact)
  double final_ee_error_m = 0.0;    // |x_e(tc) - p_G(tc)|
  double final_ee_angle_error_rad = 0.0;  // angle(R_E(tc), R_G(tc)) (pose task; else reported too)
  double max_tracking_error_m = 0.0;      // max over steps of |x_e - x_d| (all 3 components)
  double min_joint_margin_rad = 0.0;      // min over the run of the distance to a limit
  double max_null_disturbance_m = 0.0;    // max per-step |x_e change due to the null-space term|
                                          // (measured only by run(..., measure_null_disturbance = true))
  int steps = 0;
};

struct PlanResult {
  Status status = Status::kOk;      // of the optimized run (the baseline's is in baseline)
  std::string message;
  RunResult optimized;              // with problem.gain_rho
  RunResult baseline;               // gain 0, same path
  TargetMotionState target_at_capture;
  Eigen::Isometry3d grasp_pose_I = Eigen::Isometry3d::Identity();  // grasp frame at tc
  Eigen::Vector3d grasp_velocity_I_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_n_I = Eigen::Vector3d::UnitX();                // normal at tc
  Eigen::Vector3d pre_contact_point_I_m = Eigen::Vector3d::Zero();
  double approach_start_time_s = 0.0;  // start of the final approach segment
  std::shared_ptr<const ApproachPath> path;  // the planned end-effector path (for re-plan checks)
  bool planar = false;                 // task rows reduced to the plane
  int task_rows = 0;
  int redundancy = 0;                  // nj - task rows
  // The approach speed both runs flew: problem.approach_speed_m_s, or with a force limit the
  // one chosen for it (force_limited: the limit decided it, not the upper bound), found in
  // speed_evaluations optimized runs.
  double approach_speed_m_s = 0.0;
  bool force_limited = false;
  int speed_evaluations = 0;
};

// The planner with its workspace allocated once for a model (reusable for many problems of
// that model; the resolution loop allocates nothing besides the output it returns).
class Planner {
 public:
  Planner(std::shared_ptr<const model::Model> model, PlannerOptions options = {});
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  const PlannerOptions& options() const { return options_; }
  // Plans both runs (problem.gain_rho and 0). Never throws for numerical trouble: a status.
  // With problem.max_contact_force_n, first the approach speed (see there; several optimized runs).
  PlanResult plan(const Problem& problem);
  // One run with the given gain (the baseline is gain 0). measure_null_disturbance: also
  // record the end-effector displacement the null-space increment alone causes per step
  // (one extra forward kinematics pass per step; for tests).
  RunResult run(const Problem& problem, double gain_rho, bool measure_null_disturbance = false);

  struct Workspace;  // buffers (planner.cpp)

 private:
  std::shared_ptr<const model::Model> model_;
  PlannerOptions options_;
  std::unique_ptr<Workspace> ws_;
  PlanResult planAt(const Problem& problem, RunResult* optimized);
};

// Convenience: Planner(problem.model, options).plan(problem).
PlanResult plan(const Problem& problem, const PlannerOptions& options = {});

// True if all joint axes are parallel in I at the state (planar arm). axis_I receives it.
bool isPlanar(const model::Model& model, const model::State& state, Eigen::Vector3d* axis_I);

}  // namespace grapple::capture

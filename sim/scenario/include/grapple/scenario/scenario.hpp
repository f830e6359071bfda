#pragma once
// A mission scenario (mission.md "Scenarios"): a YAML file loaded into plain structs, every
// value validated. docs/scenarios.md lists every key with its unit and default.
//
// Conventions: I is the inertial frame, T the target body frame (origin at its CoM), G the
// grasp frame, B the robot base link frame. Quaternions are scalar first (Eigen's constructor
// order w, x, y, z) and map the named frame to its parent (q_IT: T -> I). Z-Y-X Euler angles
// [alpha, beta, gamma] give R = Rz(alpha) Ry(beta) Rx(gamma) (detumble.md §2). All angles are
// radians and all rates rad/s once loaded, whatever unit the file used.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "grapple/contact/contact_law.hpp"
#include "grapple/model/euler_zyx.hpp"
#include "grapple/model/model.hpp"

namespace grapple::scenario {

// Bad scenario input. The message reads "<file>:<line>: <key path>: <problem> (value: <v>)".
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(const std::string& what) : std::runtime_error(what) {}
};

struct MassProperties {
  double mass_kg = 0.0;
  Eigen::Matrix3d I_kgm2 = Eigen::Matrix3d::Zero();  // about the CoM, in the body frame
};

struct Robot {
  std::string urdf_path;            // resolved against the scenario file's folder
  std::string end_effector_link;    // URDF link carrying the end-effector point
  Eigen::Vector3d p_tip_E_m = Eigen::Vector3d::Zero();  // tip offset in that link's frame
  Eigen::VectorXd theta0_rad;       // initial joint angles, model joint order
  Eigen::VectorXd lower_rad, upper_rad;  // effective joint limits (URDF or scenario override)
  Eigen::Vector3d p_B_I_m = Eigen::Vector3d::Zero();      // base link origin in I
  Eigen::Quaterniond q_IB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_B_I_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_B_I_rad_s = Eigen::Vector3d::Zero();
  std::shared_ptr<const model::Model> model;  // loaded from urdf_path, never null after load

  // Initial floating-base state (joint rates zero).
  model::State initialState() const;
  // The end-effector point (end_effector_link, p_tip_E_m) on the model.
  model::PointRef endEffector() const;
};

enum class ShapeKind { kBox, kSphere };

struct Shape {
  ShapeKind kind = ShapeKind::kBox;
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();  // full edge lengths along T axes
  double sphere_radius_m = 0.0;
};

struct Target {
  MassProperties truth;                                   // what the plant simulates
  Shape shape;
  Eigen::Vector3d p_T_I_m = Eigen::Vector3d::Zero();      // CoM position in I
  Eigen::Quaterniond q_IT = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_T_I_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_T_I_rad_s = Eigen::Vector3d::Zero();  // angular velocity, in I
  Eigen::Vector3d p_TG_T_m = Eigen::Vector3d::Zero();     // grasp point from the CoM, in T (r_tp)
  Eigen::Vector3d u_n_T = Eigen::Vector3d::UnitX();       // unit contact normal, in T
  Eigen::Quaterniond q_TG = Eigen::Quaterniond::Identity();  // grasp frame in T
};

// The model of the target that the planner, detumbler and controller use (mission.md).
struct Estimate {
  std::optional<double> offset;  // set when the file gave `offset`: mass = (1 + offset) truth
  MassProperties mass;           // always filled
};

struct Contact {
  contact::ContactLaw law;
  double tip_radius_m = 0.02;
  bool latch = true;          // close the gripper at maximum compression
  double substep_s = 1e-5;    // plant sub-step while in contact
};

enum class TaskKind { kPosition, kPose };

struct Capture {
  double duration_s = 60.0;
  TaskKind task = TaskKind::kPosition;
  // The task of the plain pseudo-inverse run the optimization is measured against (its IEM
  // and force are the plan's baseline). Empty (not in the file): `task`. Zhang's Table 7
  // measures both of its tasks against the pose-task pseudo-inverse (capture.md §6).
  std::optional<TaskKind> baseline_task;
  bool optimize = true;          // null-space IEM descent on/off (eq. 28-31)
  // capture.base: "free" (the paper's free-floating approach) or "hold_attitude" (the base's
  // attitude actuators hold it during the approach; translation free). Planner and controller.
  bool base_attitude_held = false;
  double gain_rho = 0.03;        // [kg^-1 rad^2 / s]
  double approach_speed_m_s = 0.2;  // end-effector speed along u_n at first touch
  // The force-limited approach (issue 15): set, the capture planner flies the largest approach
  // speed whose predicted peak force (exact, at the optimized capture configuration) stays
  // within it; approach_speed_m_s is then an upper bound, and only if the file gave it
  // (approach_speed_given), else there is none (docs/scenarios.md).
  std::optional<double> max_contact_force_n;  // [N], > 0
  bool approach_speed_given = false;          // approach_speed_m_s was in the file
  double plan_rate_hz = 1.0;     // re-plan at most this often
  // Joint samples per second in a published plan (the final approach: every planner step). The
  // controller interpolates between them (quintic Hermite), so sparse samples bend the path:
  // at 1 Hz the wang7dof-20 touch came 34 ms early, at 10 Hz within 5 ms.
  double sample_rate_hz = 10.0;
  double replan_ee_error_m = 0.02;      // ee off its planned path beyond this: re-plan
  double replan_target_error_m = 0.02;  // grasp point off its prediction beyond this: re-plan
};

struct PsoSettings {
  int particles = 10;
  int iterations = 100;
  double c1 = 1.496, c2 = 1.496;
  double w_max = 0.7298, w_min = 0.4;
  std::uint64_t seed = 1;
  bool warm_start = true;  // one particle starts at the decoupled time-optimal path (ours)
};

// States at the capture instant, for the offline detumble cases (detumble.md §5).
struct CaptureState {
  double time_s = 0.0;
  Eigen::Quaterniond q_IB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_B_I_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d euler_zyx_rad = Eigen::Vector3d::Zero();       // target attitude
  Eigen::Vector3d euler_rates_rad_s = Eigen::Vector3d::Zero();   // its Z-Y-X rates
};

struct Detumble {
  Eigen::Vector3d torque_limit_nm = Eigen::Vector3d::Constant(0.6);  // per target axis
  int bezier_degree = 4;
  double w1 = 1.0;   // weight of T in eq. 23 [1/s]
  double w2 = 1.0;   // weight of the torque integral [1/(N^2 m^2 s)]
  Eigen::Vector3d final_euler_min_rad = Eigen::Vector3d::Constant(-0.5);  // eq. 24 box
  Eigen::Vector3d final_euler_max_rad = Eigen::Vector3d::Constant(0.5);
  double duration_min_s = 0.1;   // bracket of the bisection on T (eq. 22)
  double duration_max_s = 60.0;
  PsoSettings pso;
  double stop_rate_rad_s = 1e-3;  // STABILIZED when |w_t| stays below this ...
  double hold_time_s = 2.0;       // ... for this long
  std::optional<CaptureState> capture_state;
};

struct Gains {
  double kd_per_s = 4.0;
  double kp_per_s2 = 5.0;
};

struct Control {
  double rate_hz = 100.0;
  Gains base, ee;
  // Joint limits after capture (ours; the paper states none for its 7-DOF arm): coordination
  // control pushes a joint back through the arm's self-motion when it comes within this margin
  // of a limit, and the detumble path's workspace check rejects a path that needs a joint
  // inside it.
  double limit_margin_rad = 5.0 * 3.14159265358979323846 / 180.0;
  double limit_gain_per_s2 = 4.0;  // stiffness of that push [1/s^2]
};

struct Sim {
  double dt_s = 1e-3;
  double end_time_s = 0.0;  // 0 in the file: capture.duration_s + 60 s
  double watchdog_s = 0.5;  // real-time runs: older commands put the plant in SAFE
};

struct Scenario {
  std::string file;  // path as given to loadScenario
  std::string name;
  std::string description;
  Robot robot;
  Target target;
  Estimate estimate;
  Contact contact;
  Capture capture;
  Detumble detumble;
  // False when the file has no `detumble` section: the mission ends at the latch with the
  // outcome CAPTURED (mission.md "Phases"; Zhang's planar capture study).
  bool has_detumble = true;
  Control control;
  Sim sim;
};

// The tip sphere that touches the target: the URDF collision sphere on the end-effector link
// if there is one, else contact.tip_radius_m centred on the end-effector point. The centre
// carries the end-effector frame's orientation (PointRef::R_BF), so it can stand for it.
struct TipSphere {
  model::PointRef centre;
  double radius_m = 0.0;
};
TipSphere tipSphere(const Scenario& scenario);

// Loads and validates a scenario file; relative paths inside resolve against its folder.
// Throws ScenarioError (file, line, key path, value) on any problem, including the URDF's.
Scenario loadScenario(const std::string& path);

// Same from text: `file` is used in messages and its folder resolves relative paths.
Scenario loadScenarioFromString(const std::string& yaml_text, const std::string& file);

// Z-Y-X Euler conversions (quaternion from angles, angular velocity from rates): one home,
// grapple/model/euler_zyx.hpp.
using model::angularVelocityFromEulerRates;
using model::quaternionFromEulerZyx;

}  // namespace grapple::scenario

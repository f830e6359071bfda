// The project's own message types: what every participant, planner and test sees.
// Generated IDL types (idl/grapple.idl) never leave bus/ (style.md 4); each backend converts
// between these structs and its vendor's bindings. Field names carry frame and unit:
// `_I` inertial frame, `_T` target body frame, `_m`, `_rad`, `_N`, `_Nm`, `_s`, ...
// Quaternions are scalar first {w, x, y, z} and unit; rotation from the named body to I.
// operator== is memberwise and exact (bit-for-bit doubles): what a bus round trip must keep.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "grapple/mission/phase.hpp"

namespace grapple::msg {

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  // {w, x, y, z}

// Carried by every sample. DDS orders samples per writer only, so lockstep completeness is
// judged by `step`, never by arrival order across topics (mission.md "Time").
struct Header {
  std::uint64_t step = 0;      // plant step this sample belongs to (or answers)
  double sim_time_s = 0.0;     // simulation time of that step [s]
  std::string writer_id;       // participant name ("plant", "controller", ...) + instance
  std::uint64_t seq = 0;       // per-writer sequence number, from 0; gaps = lost samples

  bool operator==(const Header&) const = default;
};

// The headers of one writer's samples: step and time as given, writer_id its participant's
// name, seq its count of stamps from 0. Every bus Writer holds one (Writer::stamp); a mission
// run without a bus (grapple-analyze mission) holds one per topic of each participant, so its
// samples carry the headers the bus would have given them. [allocates: the id string]
struct HeaderStamper {
  std::string writer_id;
  std::uint64_t next_seq = 0;
  void stamp(Header& header, std::uint64_t step, double sim_time_s) {
    header.step = step;
    header.sim_time_s = sim_time_s;
    header.writer_id = writer_id;
    header.seq = next_seq++;
  }
};

struct Pose {
  Vec3 position_m{};         // frame origin in I [m]
  Quat orientation{1, 0, 0, 0};  // frame -> I

  bool operator==(const Pose&) const = default;
};

struct Twist {
  Vec3 linear_m_s{};      // frame origin velocity in I [m/s]
  Vec3 angular_rad_s{};   // angular velocity in I [rad/s]

  bool operator==(const Twist&) const = default;
};

enum class ClockMode : std::uint8_t { kLockstep = 0, kRealtime = 1 };

struct Clock {
  Header header;
  double dt_s = 0.0;                 // plant step [s]
  ClockMode mode = ClockMode::kLockstep;
  double realtime_factor = 0.0;      // X of --realtime X; 0 in lockstep
  double wall_time_s = 0.0;          // wall clock since the plant started [s]

  bool operator==(const Clock&) const = default;
};

struct RobotState {
  Header header;
  Pose base_pose_I;                  // base link frame (= base centre of mass in our URDFs)
  Twist base_twist_I;
  std::vector<double> q_rad;         // joint angles, URDF joint order
  std::vector<double> qd_rad_s;      // joint rates
  std::vector<double> tau_applied_Nm;  // joint torques actually applied this step
  std::vector<std::uint8_t> at_limit;  // 1 where a joint sits at a URDF limit
  Pose ee_pose_I;                    // end-effector tip frame
  Twist ee_twist_I;
  Vec3 system_com_I_m{};             // system centre of mass [m]
  Vec3 linear_momentum_I_Ns{};       // system linear momentum [N s]
  Vec3 angular_momentum_I_Nms{};     // system angular momentum about its centre of mass [N m s]

  bool operator==(const RobotState&) const = default;
};

struct TargetState {
  Header header;
  Pose pose_I;                       // target body frame at its centre of mass
  Twist twist_I;
  Pose grasp_pose_I;                 // grasp frame G fixed on the target
  Twist grasp_twist_I;
  Vec3 euler_torque_T_Nm{};          // I_t w_dot + w x I_t w in the target frame (true inertia)
  bool latched = false;              // rigidly attached to the end-effector

  bool operator==(const TargetState&) const = default;
};

// The plant's step k in one sample (grapple/step_state): the same clock, robot and target state
// samples it publishes on grapple/clock, grapple/robot_state and grapple/target_state, headers
// and all; header = the step's (own seq). What the mission's participants read: one sample, one
// datagram per reader per step instead of three (docs/performance.md).
struct StepState {
  Header header;
  Clock step_clock;  // not `clock`: IDL names are case-insensitive (the type Clock)
  RobotState robot;
  TargetState target;

  bool operator==(const StepState&) const = default;
};

enum class CommandMode : std::uint8_t {
  kTorque = 0,  // apply base force/torque and joint torques
  kZero = 1,    // apply nothing (coast)
  kSafe = 2,    // request SAFE: zero torques, report fault
  kEnd = 3,     // the controller's last command: apply it for this step, then the plant ends the
                // run (publishes the next state and exits). Deterministic in lockstep: the end
                // rides on the command of a known step, not on a separate sample.
};

struct ActuatorCommand {
  Header header;                     // header.step = the plant step this command answers
  CommandMode mode = CommandMode::kTorque;
  Vec3 base_force_I_N{};
  Vec3 base_torque_I_Nm{};
  std::vector<double> joint_torque_Nm;  // URDF joint order; size must equal the robot's joints
  std::uint64_t capture_plan_id = 0;    // plans the command was computed from (0 = none)
  std::uint64_t detumble_plan_id = 0;

  bool operator==(const ActuatorCommand&) const = default;
};

struct ContactEvent {
  Header header;
  std::uint32_t contact_id = 0;      // increments per contact episode, from 1
  bool in_contact = false;
  double penetration_m = 0.0;
  double penetration_rate_m_s = 0.0;
  Vec3 normal_I{};                   // unit, from target into end-effector
  Vec3 point_I_m{};
  double force_N = 0.0;              // normal force now
  double peak_force_N = 0.0;         // peak so far in this episode
  double impulse_N_s = 0.0;          // integral of force so far in this episode
  double onset_velocity_m_s = 0.0;   // relative normal velocity at first touch (v0)
  double duration_s = 0.0;           // time in contact so far

  bool operator==(const ContactEvent&) const = default;
};

// The sub-step history of one contact episode, published once when it ends (separation or
// latch). Sample i is one contact sub-step at which the law (eq. 15) was applied: the four
// sequences have equal length; sum(force_N[i] * h) is the episode's impulse_N_s and
// max(force_N) its peak_force_N (h the plant's contact sub-step).
struct ContactTrace {
  Header header;                     // step and sim time of the episode's end
  std::uint32_t contact_id = 0;      // the id of the episode's contact_event samples
  double start_time_s = 0.0;         // first touch
  double end_time_s = 0.0;           // separation or latch
  double onset_velocity_m_s = 0.0;   // v0 of eq. 22
  double lambda = 0.0;               // hysteresis damping of the episode (eq. 22) [N s/m^(a+1)]
  bool ended_by_latch = false;
  bool truncated = false;            // more sub-steps than the plant keeps: the first ones are here
  std::vector<double> t_s;           // sim time at the start of each sub-step [s]
  std::vector<double> penetration_m;          // d
  std::vector<double> penetration_rate_m_s;   // d_dot (> 0 compressing)
  std::vector<double> force_N;                // normal force applied over that sub-step

  bool operator==(const ContactTrace&) const = default;
};

struct CaptureEvent {
  Header header;
  std::uint32_t capture_id = 0;      // from 1; a re-sent event keeps its id
  double capture_time_s = 0.0;
  RobotState robot;                  // states at the latch instant
  TargetState target;
  Pose grasp_in_ee;                  // pose of grasp frame G in end-effector frame E at latch

  bool operator==(const CaptureEvent&) const = default;
};

enum class TaskMode : std::uint8_t { kPosition = 0, kPose = 1 };

struct CapturePlan {
  Header header;
  std::uint64_t plan_id = 0;         // new id per (re)plan, from 1
  TaskMode task = TaskMode::kPosition;
  double gain = 0.0;                 // null-space gain rho used
  std::uint32_t joint_count = 0;     // n
  std::vector<double> t_s;           // N sample times (absolute sim time) [s]
  std::vector<double> q_rad;         // N*n, row-major by sample
  std::vector<double> qd_rad_s;      // N*n
  std::vector<double> qdd_rad_s2;    // N*n
  double capture_time_s = 0.0;       // predicted time of touch
  std::vector<double> capture_q_rad; // predicted capture configuration (n)
  Pose capture_grasp_pose_I;         // predicted grasp frame at capture
  double predicted_iem_kg = 0.0;
  double predicted_fmax_N = 0.0;     // exact peak of the reduced model
  std::vector<double> baseline_capture_q_rad;  // unoptimized (gain 0) on the same path
  double baseline_iem_kg = 0.0;
  double baseline_fmax_N = 0.0;
  double predicted_contact_velocity_m_s = 0.0;  // v0 of the planned touch (eq. 22)

  bool operator==(const CapturePlan&) const = default;
};

struct DetumblePlan {
  Header header;
  std::uint64_t plan_id = 0;
  std::uint32_t capture_id = 0;      // the capture it answers
  std::uint32_t degree = 4;          // Bezier degree m
  std::vector<double> control_points_rad;  // 3*(m+1), row-major: [angle alpha,beta,gamma][j]
  Vec3 phi_f_rad{};                  // final Z-Y-X Euler angles
  double T_s = 0.0;                  // duration
  double start_time_s = 0.0;         // sim time the path starts
  double cost = 0.0;
  std::uint32_t iterations = 0;
  std::uint32_t converged_iteration = 0;
  double solve_time_s = 0.0;
  // "" for a plan to fly; else why the detumbler has none for this capture (no admissible
  // path, a joint limit on the way: the controller aborts with it). The path fields are then void.
  std::string rejected_reason;

  bool operator==(const DetumblePlan&) const = default;
};

// The mission's phases, their names and which end a mission: the mission library's vocabulary
// (planners/mission/include/grapple/mission/phase.hpp, header only), carried by MissionStatus.
using mission::Phase;
using mission::phaseName;
using mission::isTerminal;

// A participant's sign of life, from its own loop every period_s (idl/grapple.idl).
struct Heartbeat {
  Header header;              // step and sim time: the newest step it has handled (0 before any)
  std::string name;           // its role: plant, controller, capture-planner, detumbler, logger, ...
  std::string host;
  std::uint32_t pid = 0;
  std::uint64_t beat = 0;     // 1, 2, ... since it started
  double period_s = 0.0;
  bool leaving = false;       // its last beat, on a clean exit

  bool operator==(const Heartbeat&) const = default;
};

struct MissionStatus {
  Header header;
  Phase phase = Phase::kInit;
  std::string reason;                // why the phase changed / fault text
  double target_rate_rad_s = 0.0;    // |w_T| now
  double base_rate_rad_s = 0.0;      // |w_B| now

  bool operator==(const MissionStatus&) const = default;
};

}  // namespace grapple::msg

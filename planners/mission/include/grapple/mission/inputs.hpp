// What the mission logic is fed and what it answers, on project types (model::State, Eigen,
// the detumble path): no wire types, no DDS, no clock. The participants convert their messages
// to these at the edge (grapple/participant/mission_convert.hpp); validating a message (sizes,
// NaN) is the edge's job too, so every input here is assumed well-formed.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "grapple/detumble/bezier_path.hpp"
#include "grapple/detumble/workspace.hpp"
#include "grapple/model/model.hpp"

namespace grapple::mission {

// The plant's robot at one step: the floating-base state, the end-effector frame it measured
// and the joint torques it applied.
struct RobotSample {
  std::uint64_t step = 0;
  double t_s = 0.0;
  model::State state;
  Eigen::Vector3d p_E_I_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_IE = Eigen::Quaterniond::Identity();
  Eigen::VectorXd tau_applied_Nm;  // nj
};

// The true target at one step (the plant's), with the Euler torque it needs (what the arm
// exerts on it, in T) and whether the plant's latch holds it.
struct TargetSample {
  std::uint64_t step = 0;
  double t_s = 0.0;
  Eigen::Quaterniond q_IT = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_T_I_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_T_I_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_T_I_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d euler_torque_T_Nm = Eigen::Vector3d::Zero();
  bool latched = false;
};

// The capture plan: the joint trajectory to fly (N samples, row-major [sample][joint]) and what
// it predicts.
struct CapturePlan {
  std::uint64_t plan_id = 0;
  std::uint64_t planned_at_step = 0;
  int joint_count = 0;
  std::vector<double> t_s, q_rad, qd_rad_s, qdd_rad_s2;
  double capture_time_s = 0.0;  // the plan's contact time
  double predicted_fmax_n = 0.0;
  double predicted_iem_kg = 0.0;
  double predicted_contact_velocity_m_s = 0.0;
};

struct ContactEvent {
  std::uint32_t contact_id = 0;  // 1: the first touch, the capture impact
  bool in_contact = false;       // true: the touch begins; false: it ended (peak and duration final)
  double t_s = 0.0;
  double onset_velocity_m_s = 0.0;
  double peak_force_n = 0.0;
  double duration_s = 0.0;
};

// The latch: the robot and the target just after the capture impulse and the grasp measured
// from them.
struct CaptureEvent {
  std::uint32_t capture_id = 0;
  double capture_time_s = 0.0;
  model::State robot;
  TargetSample target;
  detumble::GraspGeometry grasp;
};

// The detumbling path for a capture, or why there is none (rejected_reason not empty: the
// path is then void).
struct DetumblePlan {
  std::uint64_t plan_id = 0;
  std::uint32_t capture_id = 0;
  detumble::BezierPath path;
  double start_time_s = 0.0;
  double T_s = 0.0;
  std::string rejected_reason;
};

// The answer to one step. u = [base force in I (3); base torque in I (3); joint torques (nj)].
enum class CommandMode : std::uint8_t { kTorque, kZero, kSafe, kEnd };
struct Command {
  std::uint64_t step = 0;
  double t_s = 0.0;
  CommandMode mode = CommandMode::kTorque;
  Eigen::VectorXd u;
  std::uint64_t capture_plan_id = 0;
  std::uint64_t detumble_plan_id = 0;  // 1 while the detumble path is flown
};

}  // namespace grapple::mission

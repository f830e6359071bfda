// Deterministic samples for the logger tests: the test publisher sends makeSample<T>(k) and the
// tests rebuild the same sample to compare with what the logger's file gives back. Values are
// chosen to be awkward for a text round trip (1/3, 1e-300, negative zero, 2^53+1 integers,
// quotes and non-ASCII in strings).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "grapple/bus/messages.hpp"

namespace grapple::logger_test {

inline double awkward(std::uint64_t k, int i) {
  const double x = static_cast<double>(k) + 0.1 * i;
  switch (i % 5) {
    case 0: return std::sin(x) / 3.0;
    case 1: return 1e-300 * (1.0 + x);
    case 2: return -0.0 - x * 1e7;
    case 3: return 1.0 / (3.0 + x);
    default: return std::exp(x / 50.0) * 1e12;
  }
}

inline msg::Vec3 vec3(std::uint64_t k, int i) { return {awkward(k, i), awkward(k, i + 1), awkward(k, i + 2)}; }
inline msg::Pose pose(std::uint64_t k, int i) {
  return {vec3(k, i), {std::cos(0.01 * k), std::sin(0.01 * k), 0.0, -0.0}};
}
inline msg::Twist twist(std::uint64_t k, int i) { return {vec3(k, i), vec3(k, i + 3)}; }
inline std::vector<double> series(std::uint64_t k, int n, int i) {
  std::vector<double> v;
  for (int j = 0; j < n; ++j) v.push_back(awkward(k, i + j));
  return v;
}

inline void fill(std::uint64_t k, msg::Clock& s) {
  s.dt_s = 1e-3;
  s.mode = k % 2 ? msg::ClockMode::kRealtime : msg::ClockMode::kLockstep;
  s.realtime_factor = awkward(k, 1);
  s.wall_time_s = awkward(k, 3);
}
inline void fill(std::uint64_t k, msg::RobotState& s) {
  s.base_pose_I = pose(k, 0);
  s.base_twist_I = twist(k, 1);
  s.q_rad = series(k, 7, 2);
  s.qd_rad_s = series(k, 7, 3);
  s.tau_applied_Nm = series(k, 7, 4);
  s.at_limit = {0, 1, 0, 0, 0, static_cast<std::uint8_t>(k % 2), 255};
  s.ee_pose_I = pose(k, 5);
  s.ee_twist_I = twist(k, 6);
  s.system_com_I_m = vec3(k, 7);
  s.linear_momentum_I_Ns = vec3(k, 8);
  s.angular_momentum_I_Nms = vec3(k, 9);
}
inline void fill(std::uint64_t k, msg::TargetState& s) {
  s.pose_I = pose(k, 1);
  s.twist_I = twist(k, 2);
  s.grasp_pose_I = pose(k, 3);
  s.grasp_twist_I = twist(k, 4);
  s.euler_torque_T_Nm = vec3(k, 5);
  s.latched = k % 3 == 0;
}
inline void fill(std::uint64_t k, msg::ActuatorCommand& s) {
  s.mode = k % 3 == 0 ? msg::CommandMode::kTorque : (k % 3 == 1 ? msg::CommandMode::kZero : msg::CommandMode::kSafe);
  s.base_force_I_N = vec3(k, 1);
  s.base_torque_I_Nm = vec3(k, 2);
  s.joint_torque_Nm = series(k, 7, 3);
  s.capture_plan_id = (std::uint64_t{1} << 53) + 1 + k;
  s.detumble_plan_id = k;
}
inline void fill(std::uint64_t k, msg::ContactEvent& s) {
  s.contact_id = static_cast<std::uint32_t>(k + 1);
  s.in_contact = k % 2 == 0;
  s.penetration_m = awkward(k, 1);
  s.penetration_rate_m_s = awkward(k, 2);
  s.normal_I = vec3(k, 3);
  s.point_I_m = vec3(k, 4);
  s.force_N = awkward(k, 5);
  s.peak_force_N = awkward(k, 6);
  s.impulse_N_s = awkward(k, 7);
  s.onset_velocity_m_s = awkward(k, 8);
  s.duration_s = awkward(k, 9);
}
inline void fill(std::uint64_t k, msg::ContactTrace& s) {
  s.contact_id = static_cast<std::uint32_t>(k + 1);
  s.start_time_s = awkward(k, 1);
  s.end_time_s = awkward(k, 2);
  s.onset_velocity_m_s = awkward(k, 3);
  s.lambda = awkward(k, 4);
  s.ended_by_latch = k % 2 == 0;
  s.truncated = k % 3 == 0;
  const int n = static_cast<int>(k % 4) * 60;  // empty on k = 0 (mod 4)
  s.t_s = series(k, n, 5);
  s.penetration_m = series(k, n, 6);
  s.penetration_rate_m_s = series(k, n, 7);
  s.force_N = series(k, n, 8);
}
inline void fill(std::uint64_t k, msg::CaptureEvent& s) {
  s.capture_id = static_cast<std::uint32_t>(k + 1);
  s.capture_time_s = awkward(k, 1);
  fill(k, s.robot);
  fill(k, s.target);
  s.grasp_in_ee = pose(k, 2);
}
inline void fill(std::uint64_t k, msg::CapturePlan& s) {
  s.plan_id = k + 1;
  s.task = k % 2 ? msg::TaskMode::kPose : msg::TaskMode::kPosition;
  s.gain = awkward(k, 1);
  s.joint_count = 7;
  s.t_s = series(k, 20, 2);
  s.q_rad = series(k, 140, 3);
  s.qd_rad_s = series(k, 140, 4);
  s.qdd_rad_s2 = series(k, 140, 5);
  s.capture_time_s = awkward(k, 6);
  s.capture_q_rad = series(k, 7, 7);
  s.capture_grasp_pose_I = pose(k, 8);
  s.predicted_iem_kg = awkward(k, 9);
  s.predicted_fmax_N = awkward(k, 10);
  s.baseline_capture_q_rad = series(k, 7, 11);
  s.baseline_iem_kg = awkward(k, 12);
  s.baseline_fmax_N = awkward(k, 13);
  s.predicted_contact_velocity_m_s = awkward(k, 14);
}
inline void fill(std::uint64_t k, msg::DetumblePlan& s) {
  s.plan_id = k + 1;
  s.capture_id = 1;
  s.degree = 8;
  s.control_points_rad = series(k, 27, 1);
  s.phi_f_rad = vec3(k, 2);
  s.T_s = awkward(k, 3);
  s.start_time_s = awkward(k, 4);
  s.cost = awkward(k, 5);
  s.iterations = 100;
  s.converged_iteration = static_cast<std::uint32_t>(k);
  s.solve_time_s = awkward(k, 6);
  s.rejected_reason = k % 2 ? "" : "rejected " + std::to_string(k);
}
inline void fill(std::uint64_t k, msg::MissionStatus& s) {
  s.phase = static_cast<msg::Phase>(1 + k % 4);  // APPROACH..DETUMBLING: never terminal
  s.reason = "step " + std::to_string(k) + " \"quoted\" \\ ü\n";
  s.target_rate_rad_s = awkward(k, 1);
  s.base_rate_rad_s = awkward(k, 2);
}
inline void fill(std::uint64_t k, msg::Heartbeat& s) {
  s.name = k % 2 ? "controller" : "plant \"ü\"";
  s.host = "host-" + std::to_string(k);
  s.pid = static_cast<std::uint32_t>(1000 + k);
  s.beat = k + 1;
  s.period_s = awkward(k, 1);
  s.leaving = k % 3 == 0;
}

// Sample k of writer `writer`: header.step = k, header.seq = seq.
template <class T>
T makeSample(std::uint64_t k, std::uint64_t seq, const std::string& writer) {
  T s{};
  s.header.step = k;
  s.header.sim_time_s = 1e-3 * static_cast<double>(k) + 1.0 / 3.0;
  s.header.writer_id = writer;
  s.header.seq = seq;
  fill(k, s);
  return s;
}

// The plant's step sample: its parts are the samples k of clock, robot_state and target_state,
// headers and all (what the logger logs them as).
template <>
inline msg::StepState makeSample<msg::StepState>(std::uint64_t k, std::uint64_t seq, const std::string& writer) {
  msg::StepState s{};
  s.step_clock = makeSample<msg::Clock>(k, seq, writer);
  s.robot = makeSample<msg::RobotState>(k, seq, writer);
  s.target = makeSample<msg::TargetState>(k, seq, writer);
  s.header = s.robot.header;
  return s;
}

}  // namespace grapple::logger_test

#include "samples.hpp"

namespace grapple::bus::testing {
namespace {

// Successive distinct doubles for sample i; exactly representable, no NaN.
struct Gen {
  std::uint64_t i;
  double k = 0;
  double d() { return static_cast<double>(i) * 1000.0 + (k += 1.0) * 0.5 - 3.25; }
  std::uint32_t u32() { return static_cast<std::uint32_t>(d() * 2.0 + 1e6); }
  std::uint64_t u64() { return static_cast<std::uint64_t>(d() * 2.0 + 1e6) << 20; }
};

void fill(msg::Header& h, Gen& g, std::size_t n) {
  h.step = g.u64();
  h.sim_time_s = g.d();
  h.writer_id = "writer-" + std::to_string(g.i) + "-" + std::string(n % 64, 'w') + "-\xc3\xa9";
  h.seq = g.i;
}
void fill(msg::Vec3& v, Gen& g) { for (double& x : v) x = g.d(); }
void fill(msg::Quat& q, Gen& g) { for (double& x : q) x = g.d(); }
void fill(msg::Pose& p, Gen& g) { fill(p.position_m, g); fill(p.orientation, g); }
void fill(msg::Twist& t, Gen& g) { fill(t.linear_m_s, g); fill(t.angular_rad_s, g); }
void fill(std::vector<double>& v, Gen& g, std::size_t n) {
  v.resize(n);
  for (double& x : v) x = g.d();
}

void fill(msg::RobotState& s, Gen& g, std::size_t n) {
  fill(s.header, g, n);
  fill(s.base_pose_I, g);
  fill(s.base_twist_I, g);
  fill(s.q_rad, g, n);
  fill(s.qd_rad_s, g, n);
  fill(s.tau_applied_Nm, g, n);
  s.at_limit.resize(n);
  for (std::size_t j = 0; j < n; ++j) s.at_limit[j] = static_cast<std::uint8_t>((j + g.i) % 251);
  fill(s.ee_pose_I, g);
  fill(s.ee_twist_I, g);
  fill(s.system_com_I_m, g);
  fill(s.linear_momentum_I_Ns, g);
  fill(s.angular_momentum_I_Nms, g);
}

void fill(msg::TargetState& s, Gen& g, std::size_t n) {
  fill(s.header, g, n);
  fill(s.pose_I, g);
  fill(s.twist_I, g);
  fill(s.grasp_pose_I, g);
  fill(s.grasp_twist_I, g);
  fill(s.euler_torque_T_Nm, g);
  s.latched = g.i % 2 == 1;
}

}  // namespace

template <>
msg::Clock makeSample<msg::Clock>(std::uint64_t i, std::size_t n) {
  Gen g{i};
  msg::Clock s;
  fill(s.header, g, n);
  s.dt_s = g.d();
  s.mode = i % 2 == 0 ? msg::ClockMode::kRealtime : msg::ClockMode::kLockstep;
  s.realtime_factor = g.d();
  s.wall_time_s = g.d();
  return s;
}

template <>
msg::RobotState makeSample<msg::RobotState>(std::uint64_t i, std::size_t n) {
  Gen g{i};
  msg::RobotState s;
  fill(s, g, n);
  return s;
}

template <>
msg::TargetState makeSample<msg::TargetState>(std::uint64_t i, std::size_t n) {
  Gen g{i};
  msg::TargetState s;
  fill(s, g, n);
  return s;
}

template <>
msg::StepState makeSample<msg::StepState>(std::uint64_t i, std::size_t n) {
  Gen g{i};
  msg::StepState s;
  fill(s.header, g, n);
  s.step_clock = makeSample<msg::Clock>(i, n);
  s.robot = makeSample<msg::RobotState>(i + 1, n);
  s.target = makeSample<msg::TargetState>(i + 2, n);
  return s;
}

template <>
msg::ActuatorCommand makeSample<msg::ActuatorCommand>(std::uint64_t i, std::size_t n) {
  Gen g{i};
  msg::ActuatorCommand s;
  fill(s.header, g, n);
  s.mode = static_cast<msg::CommandMode>(1 + i % 2);
  fill(s.base_force_I_N, g);
  fill(s.base_torque_I_Nm, g);
  fill(s.joint_torque_Nm, g, n);
  s.capture_plan_id = g.u64();
  s.detumble_plan_id = g.u64();
  return s;
}

template <>
msg::ContactEvent makeSample<msg::ContactEvent>(std::uint64_t i, std::size_t n) {
  Gen g{i};
  msg::ContactEvent s;
  fill(s.header, g, n);
  s.contact_id = g.u32();
  s.in_contact = i % 2 == 0;
  s.penetration_m = g.d();
  s.penetration_rate_m_s = g.d();
  fill(s.normal_I, g);
  fill(s.point_I_m, g);
  s.force_N = g.d();
  s.peak_force_N = g.d();
  s.impulse_N_s = g.d();
  s.onset_velocity_m_s = g.d();
  s.duration_s = g.d();
  return s;
}

template <>
msg::ContactTrace makeSample<msg::ContactTrace>(std::uint64_t i, std::size_t n) {
  Gen g{i};
  msg::ContactTrace s;
  fill(s.header, g, n);
  s.contact_id = g.u32();
  s.start_time_s = g.d();
  s.end_time_s = g.d();
  s.onset_velocity_m_s = g.d();
  s.lambda = g.d();
  s.ended_by_latch = i % 2 == 0;
  s.truncated = i % 3 == 1;
  fill(s.t_s, g, n);
  fill(s.penetration_m, g, n);
  fill(s.penetration_rate_m_s, g, n);
  fill(s.force_N, g, n);
  return s;
}

template <>
msg::CaptureEvent makeSample<msg::CaptureEvent>(std::uint64_t i, std::size_t n) {
  Gen g{i};
  msg::CaptureEvent s;
  fill(s.header, g, n);
  s.capture_id = g.u32();
  s.capture_time_s = g.d();
  fill(s.robot, g, n);
  fill(s.target, g, n);
  fill(s.grasp_in_ee, g);
  return s;
}

template <>
msg::CapturePlan makeSample<msg::CapturePlan>(std::uint64_t i, std::size_t n) {
  Gen g{i};
  msg::CapturePlan s;
  fill(s.header, g, n);
  s.plan_id = i + 1;
  s.task = i % 2 == 0 ? msg::TaskMode::kPose : msg::TaskMode::kPosition;
  s.gain = g.d();
  s.joint_count = g.u32();
  fill(s.t_s, g, n);
  fill(s.q_rad, g, n);
  fill(s.qd_rad_s, g, n);
  fill(s.qdd_rad_s2, g, n);
  s.capture_time_s = g.d();
  fill(s.capture_q_rad, g, n);
  fill(s.capture_grasp_pose_I, g);
  s.predicted_iem_kg = g.d();
  s.predicted_fmax_N = g.d();
  fill(s.baseline_capture_q_rad, g, n);
  s.baseline_iem_kg = g.d();
  s.baseline_fmax_N = g.d();
  s.predicted_contact_velocity_m_s = g.d();
  return s;
}

template <>
msg::DetumblePlan makeSample<msg::DetumblePlan>(std::uint64_t i, std::size_t n) {
  Gen g{i};
  msg::DetumblePlan s;
  fill(s.header, g, n);
  s.plan_id = i + 1;
  s.capture_id = g.u32();
  s.degree = g.u32();
  fill(s.control_points_rad, g, n);
  fill(s.phi_f_rad, g);
  s.T_s = g.d();
  s.start_time_s = g.d();
  s.cost = g.d();
  s.iterations = g.u32();
  s.converged_iteration = g.u32();
  s.solve_time_s = g.d();
  s.rejected_reason = i % 2 ? std::string() : "no plan " + std::to_string(i) + std::string(n % 32, 'r');
  return s;
}

template <>
msg::MissionStatus makeSample<msg::MissionStatus>(std::uint64_t i, std::size_t n) {
  Gen g{i};
  msg::MissionStatus s;
  fill(s.header, g, n);
  s.phase = static_cast<msg::Phase>(1 + i % 8);
  s.reason.clear();
  for (std::size_t j = 0; j < n; ++j) s.reason += static_cast<char>('a' + (i + j) % 26);
  s.target_rate_rad_s = g.d();
  s.base_rate_rad_s = g.d();
  return s;
}

template <>
msg::Heartbeat makeSample<msg::Heartbeat>(std::uint64_t i, std::size_t n) {
  Gen g{i};
  msg::Heartbeat s;
  fill(s.header, g, n);
  s.name = "participant-" + std::to_string(i) + std::string(n % 32, 'n');
  s.host = "host-\xc3\xa9-" + std::to_string(i);
  s.pid = g.u32();
  s.beat = g.u64();
  s.period_s = g.d();
  s.leaving = i % 2 == 1;
  return s;
}

}  // namespace grapple::bus::testing

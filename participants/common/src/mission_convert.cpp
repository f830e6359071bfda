#include "grapple/participant/mission_convert.hpp"

#include "grapple/participant/convert.hpp"

namespace grapple::participant {

mission::RobotSample robotSampleFromMsg(const model::Model& model, const msg::RobotState& m) {
  mission::RobotSample s;
  s.step = m.header.step;
  s.t_s = m.header.sim_time_s;
  s.state = robotStateFromMsg(model, m);
  s.p_E_I_m = vec(m.ee_pose_I.position_m);
  s.q_IE = quat(m.ee_pose_I.orientation);
  s.tau_applied_Nm = Eigen::Map<const Eigen::VectorXd>(m.tau_applied_Nm.data(), static_cast<Eigen::Index>(m.tau_applied_Nm.size()));
  return s;
}

mission::TargetSample targetSampleFromMsg(const msg::TargetState& m) {
  mission::TargetSample s;
  s.step = m.header.step;
  s.t_s = m.header.sim_time_s;
  s.q_IT = quat(m.pose_I.orientation);
  s.p_T_I_m = vec(m.pose_I.position_m);
  s.v_T_I_m_s = vec(m.twist_I.linear_m_s);
  s.w_T_I_rad_s = vec(m.twist_I.angular_rad_s);
  s.euler_torque_T_Nm = vec(m.euler_torque_T_Nm);
  s.latched = m.latched;
  return s;
}

mission::CapturePlan capturePlanFromMsg(const msg::CapturePlan& m) {
  mission::CapturePlan p;
  p.plan_id = m.plan_id;
  p.planned_at_step = m.header.step;
  p.joint_count = static_cast<int>(m.joint_count);
  p.t_s = m.t_s;
  p.q_rad = m.q_rad;
  p.qd_rad_s = m.qd_rad_s;
  p.qdd_rad_s2 = m.qdd_rad_s2;
  p.capture_time_s = m.capture_time_s;
  p.predicted_fmax_n = m.predicted_fmax_N;
  p.predicted_iem_kg = m.predicted_iem_kg;
  p.predicted_contact_velocity_m_s = m.predicted_contact_velocity_m_s;
  return p;
}

mission::ContactEvent contactFromMsg(const msg::ContactEvent& m) {
  return {.contact_id = m.contact_id, .in_contact = m.in_contact, .t_s = m.header.sim_time_s,
          .onset_velocity_m_s = m.onset_velocity_m_s, .peak_force_n = m.peak_force_N, .duration_s = m.duration_s};
}

mission::CaptureEvent captureFromMsg(const model::Model& model, const model::PointRef& ee, const msg::CaptureEvent& m) {
  mission::CaptureEvent c;
  c.capture_id = m.capture_id;
  c.capture_time_s = m.capture_time_s;
  c.robot = robotStateFromMsg(model, m.robot);
  c.target = targetSampleFromMsg(m.target);
  c.grasp = graspFromMsg(model, ee, m.robot, m.target);
  return c;
}

mission::DetumblePlan detumblePlanFromMsg(const msg::DetumblePlan& m) {
  mission::DetumblePlan p;
  p.plan_id = m.plan_id;
  p.capture_id = m.capture_id;
  p.rejected_reason = m.rejected_reason;
  if (!p.rejected_reason.empty()) return p;
  p.path = pathFromMsg(m);
  p.start_time_s = m.start_time_s;
  p.T_s = m.T_s;
  return p;
}

mission::StatusReport statusFromMsg(const msg::MissionStatus& m) {
  using From = mission::StatusReport::From;
  const From from = m.header.writer_id.rfind("controller", 0) == 0 ? From::kController
                    : m.header.writer_id.rfind("plant", 0) == 0   ? From::kPlant
                                                                  : From::kOther;
  return {.from = from, .phase = m.phase, .reason = m.reason, .step = m.header.step, .t_s = m.header.sim_time_s};
}

void commandToMsg(const mission::Command& c, msg::ActuatorCommand& out) {
  out.header.step = c.step;
  out.header.sim_time_s = c.t_s;
  switch (c.mode) {
    case mission::CommandMode::kTorque: out.mode = msg::CommandMode::kTorque; break;
    case mission::CommandMode::kZero: out.mode = msg::CommandMode::kZero; break;
    case mission::CommandMode::kSafe: out.mode = msg::CommandMode::kSafe; break;
    case mission::CommandMode::kEnd: out.mode = msg::CommandMode::kEnd; break;
  }
  const Eigen::Index nj = c.u.size() - 6;
  out.base_force_I_N = {c.u[0], c.u[1], c.u[2]};
  out.base_torque_I_Nm = {c.u[3], c.u[4], c.u[5]};
  out.joint_torque_Nm.resize(static_cast<std::size_t>(nj));
  for (Eigen::Index j = 0; j < nj; ++j) out.joint_torque_Nm[static_cast<std::size_t>(j)] = c.u[6 + j];
  out.capture_plan_id = c.capture_plan_id;
  out.detumble_plan_id = c.detumble_plan_id;
}

}  // namespace grapple::participant

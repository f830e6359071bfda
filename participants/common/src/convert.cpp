#include "grapple/participant/convert.hpp"

#include "grapple/detumble/from_scenario.hpp"

#include <fmt/core.h>

#include <stdexcept>

namespace grapple::participant {

detumble::GraspGeometry graspFromMsg(const model::Model& model, const model::PointRef& ee, const msg::RobotState& robot,
                                     const msg::TargetState& target) {
  return detumble::graspFromRobot(model, ee, robotStateFromMsg(model, robot), vec(target.pose_I.position_m),
                                  detumble::eulerZyxFromQuaternion(quat(target.pose_I.orientation)),
                                  vec(target.twist_I.linear_m_s));
}

model::State robotStateFromMsg(const model::Model& model, const msg::RobotState& m) {
  if (static_cast<int>(m.q_rad.size()) != model.nj() ||
      static_cast<int>(m.qd_rad_s.size()) != model.nj()) {
    throw std::invalid_argument(fmt::format(
        "robot_state from '{}' has {} joint angles and {} rates; the robot has {} joints",
        m.header.writer_id, m.q_rad.size(), m.qd_rad_s.size(), model.nj()));
  }
  model::State s = model.zeroState();
  s.p_B_I = vec(m.base_pose_I.position_m);
  s.q_IB = quat(m.base_pose_I.orientation);
  s.v_B_I = vec(m.base_twist_I.linear_m_s);
  s.w_B_I = vec(m.base_twist_I.angular_rad_s);
  for (int j = 0; j < model.nj(); ++j) {
    s.theta_rad[j] = m.q_rad[static_cast<std::size_t>(j)];
    s.theta_dot_rad_s[j] = m.qd_rad_s[static_cast<std::size_t>(j)];
  }
  return s;
}

detumble::BezierPath pathFromMsg(const msg::DetumblePlan& p) {
  const int m = static_cast<int>(p.degree);
  if (m < detumble::kMinDegree || m > detumble::kMaxDegree ||
      p.control_points_rad.size() != static_cast<std::size_t>(3 * (m + 1)))
    throw std::invalid_argument(fmt::format(
        "detumble plan {} from '{}': degree {} with {} control point values", p.plan_id,
        p.header.writer_id, p.degree, p.control_points_rad.size()));
  detumble::BezierPath b;
  b.degree = m;
  b.duration_s = p.T_s;
  b.control_points.resize(3, m + 1);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j <= m; ++j)
      b.control_points(i, j) = p.control_points_rad[static_cast<std::size_t>(i * (m + 1) + j)];
  return b;
}

}  // namespace grapple::participant

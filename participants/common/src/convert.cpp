#include "grapple/participant/convert.hpp"

#include <fmt/core.h>

#include <stdexcept>

namespace grapple::participant {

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

}  // namespace grapple::participant

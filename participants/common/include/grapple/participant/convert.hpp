// Conversions between bus messages and the model's types that more than one participant needs.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grapple/bus/messages.hpp"
#include "grapple/detumble/bezier_path.hpp"
#include "grapple/detumble/workspace.hpp"
#include "grapple/model/model.hpp"

namespace grapple::participant {

inline Eigen::Vector3d vec(const msg::Vec3& v) { return {v[0], v[1], v[2]}; }
// {w, x, y, z} -> unit quaternion.
inline Eigen::Quaterniond quat(const msg::Quat& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

// The floating-base state in a robot_state sample. Throws std::invalid_argument naming the
// writer when the joint counts differ from the model's.
model::State robotStateFromMsg(const model::Model& model, const msg::RobotState& m);

// The rigid grasp of a capture (the capture event's robot and target states, just after the
// capture impulse): the end-effector frame ee in the target frame, the target CoM's position
// and velocity (detumble::GraspGeometry). The controller, the detumbler and the launcher all
// take it from here.
detumble::GraspGeometry graspFromMsg(const model::Model& model, const model::PointRef& ee, const msg::RobotState& robot,
                                     const msg::TargetState& target);

// The Bezier path of a detumble plan (control points row-major [angle][j], T). Throws
// std::invalid_argument when the degree is outside [4, 16] or the point count does not match.
detumble::BezierPath pathFromMsg(const msg::DetumblePlan& p);

}  // namespace grapple::participant

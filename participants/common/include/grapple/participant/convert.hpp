// Conversions between bus messages and the model's types (Eigen), both ways: the one home of
// them for every participant (the mission's inputs: mission_convert.hpp).
#pragma once

#include <vector>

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

// The other way: Eigen -> message fields.
inline msg::Vec3 vec3Msg(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
// {w, x, y, z} as given (not normalized).
inline msg::Quat quatMsg(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
// The unit quaternion of a rotation matrix, {w, x, y, z}.
inline msg::Quat rotationMsg(const Eigen::Matrix3d& R) { return quatMsg(Eigen::Quaterniond(R).normalized()); }
inline msg::Pose poseMsg(const Eigen::Isometry3d& X) { return {vec3Msg(X.translation()), rotationMsg(X.linear())}; }
inline std::vector<double> stdVector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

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

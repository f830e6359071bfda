#include "grapple/detumble/workspace.hpp"

#include <algorithm>
#include <cmath>

#include "grapple/detumble/euler.hpp"

namespace grapple::detumble {

GraspGeometry graspFromRobot(const model::Model& model, const model::PointRef& ee,
                             const model::State& robot_at_capture, const Eigen::Vector3d& p_T_I_m,
                             const Eigen::Vector3d& phi_s_rad) {
  model::Data data(model);
  model::forwardKinematics(model, data, robot_at_capture);
  const Eigen::Isometry3d X_IE = model::pointPose(model, data, ee);
  const Eigen::Matrix3d R_IT = rotationZyx(phi_s_rad);
  GraspGeometry g;
  g.p_T_I_m = p_T_I_m;
  g.p_TE_T_m = R_IT.transpose() * (X_IE.translation() - p_T_I_m);
  g.R_TE = R_IT.transpose() * X_IE.linear();
  return g;
}

GraspGeometry graspFromScenario(const scenario::Scenario& s, const Eigen::Vector3d& phi_s_rad) {
  const model::Model& model = *s.robot.model;
  model::Data data(model);
  model::forwardKinematics(model, data, s.robot.initialState());
  const Eigen::Isometry3d X_IE = model::pointPose(model, data, s.robot.endEffector());
  GraspGeometry g;
  g.p_TE_T_m = s.target.p_TG_T_m;
  g.R_TE = s.target.q_TG.normalized().toRotationMatrix();  // E = G at the latch
  g.p_T_I_m = X_IE.translation() - rotationZyx(phi_s_rad) * g.p_TE_T_m;
  return g;
}

int workspaceSamples(const BezierPath& path, const WorkspaceOptions& options) {
  double step = 0.0;  // max_j |P_j+1 - P_j|_inf
  for (int j = 0; j < path.degree; ++j)
    step = std::max(step, (path.control_points.col(j + 1) - path.control_points.col(j))
                              .cwiseAbs()
                              .maxCoeff());
  const double n = std::ceil(path.degree * step / options.max_angle_step_rad);
  return std::clamp(static_cast<int>(n), 1, options.max_samples);
}

namespace {

class IkWorkspace {
 public:
  IkWorkspace(std::shared_ptr<const model::Model> model, model::PointRef ee, model::State start,
              GraspGeometry grasp, WorkspaceOptions options)
      : model_(std::move(model)),
        data_(*model_),
        ee_(ee),
        start_(std::move(start)),
        state_(start_),
        grasp_(grasp),
        o_(options) {}

  bool operator()(const BezierPath& path) {
    const int n = workspaceSamples(path, o_);
    state_ = start_;
    for (int k = 0; k <= n; ++k) {
      const double t = path.duration_s * double(k) / double(n);
      const Eigen::Matrix3d R_IT = rotationZyx(path.phi(t));
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = R_IT * grasp_.R_TE;
      X.translation() = grasp_.p_T_I_m + R_IT * grasp_.p_TE_T_m;
      previous_ = state_.theta_rad;
      const model::IkResult r = model::inverseKinematicsPose(*model_, data_, state_, ee_, X, o_.ik);
      if (!(r.error <= o_.ik_accept_error)) return false;
      if (k > 0 && (state_.theta_rad - previous_).cwiseAbs().maxCoeff() > o_.max_joint_step_rad)
        return false;
    }
    return true;
  }

 private:
  std::shared_ptr<const model::Model> model_;
  model::Data data_;
  model::PointRef ee_;
  model::State start_, state_;
  GraspGeometry grasp_;
  WorkspaceOptions o_;
  Eigen::VectorXd previous_;
};

}  // namespace

WorkspaceCheck makeWorkspaceCheck(std::shared_ptr<const model::Model> model, model::PointRef ee,
                                  model::State robot_at_capture, GraspGeometry grasp,
                                  WorkspaceOptions options) {
  auto ws = std::make_shared<IkWorkspace>(std::move(model), ee, std::move(robot_at_capture), grasp,
                                          options);
  return [ws](const BezierPath& path) { return (*ws)(path); };
}

}  // namespace grapple::detumble

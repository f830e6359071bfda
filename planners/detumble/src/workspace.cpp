#include "grapple/detumble/workspace.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "grapple/detumble/euler.hpp"

namespace grapple::detumble {

GraspGeometry graspFromRobot(const model::Model& model, const model::PointRef& ee,
                             const model::State& robot_at_capture, const Eigen::Vector3d& p_T_I_m,
                             const Eigen::Vector3d& phi_s_rad, const Eigen::Vector3d& v_T_I_m_s) {
  model::Data data(model);
  model::forwardKinematics(model, data, robot_at_capture);
  const Eigen::Isometry3d X_IE = model::pointPose(model, data, ee);
  const Eigen::Matrix3d R_IT = rotationZyx(phi_s_rad);
  GraspGeometry g;
  g.p_T_I_m = p_T_I_m;
  g.p_TE_T_m = R_IT.transpose() * (X_IE.translation() - p_T_I_m);
  g.R_TE = R_IT.transpose() * X_IE.linear();
  g.v_T_I_m_s = v_T_I_m_s;
  return g;
}

ComReference targetComReference(const BezierPath& path, const GraspGeometry& g, double t) {
  const int m = path.degree;
  const double T = path.duration_s;
  const double u = 1.0 - std::clamp(t / T, 0.0, 1.0);  // 1 - s
  const double u_m2 = std::pow(u, m - 2);
  ComReference r;
  r.p_I_m = g.p_T_I_m + (T / m) * (1.0 - u_m2 * u * u) * g.v_T_I_m_s;
  r.v_I_m_s = (u_m2 * u) * g.v_T_I_m_s;
  r.a_I_m_s2 = (-(m - 1) / T * u_m2) * g.v_T_I_m_s;
  if (t >= T) r.v_I_m_s.setZero(), r.a_I_m_s2.setZero();
  return r;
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

// A joint already inside the limit margin at the capture (the capture planner's barrier lets it
// end a little inside, and a real-time approach wanders) is not a reason to reject a path; it
// may not come closer to its limit than it started, less this slack (IK rounding between samples).
constexpr double kLimitSlackRad = 0.01;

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

  bool operator()(const BezierPath& path) { return check(path, nullptr); }

  bool check(const BezierPath& path, std::string* why) {
    const int n = workspaceSamples(path, o_);
    state_ = start_;
    const bool limits = o_.lower_rad.size() == model_->nj() && o_.upper_rad.size() == model_->nj();
    for (int k = 0; k <= n; ++k) {
      const double t = path.duration_s * double(k) / double(n);
      const Eigen::Matrix3d R_IT = rotationZyx(path.phi(t));
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = R_IT * grasp_.R_TE;
      X.translation() = targetComReference(path, grasp_, t).p_I_m + R_IT * grasp_.p_TE_T_m;
      previous_ = state_.theta_rad;
      const model::IkResult r = model::inverseKinematicsPose(*model_, data_, state_, ee_, X, o_.ik);
      if (!(r.error <= o_.ik_accept_error)) {
        if (why)
          *why = fmt::format("at t = {:.4g} s of {:.4g} s the grasp pose is out of reach (IK error {:.3g})", t,
                             path.duration_s, r.error);
        return false;
      }
      if (k > 0 && (state_.theta_rad - previous_).cwiseAbs().maxCoeff() > o_.max_joint_step_rad) {
        if (why)
          *why = fmt::format("at t = {:.4g} s of {:.4g} s the arm would have to jump to another IK branch", t,
                             path.duration_s);
        return false;
      }
      if (!limits) continue;
      if (k == 0) {  // a joint that starts inside the margin may not go deeper (kLimitSlackRad)
        margin_lo_.resize(model_->nj());
        margin_hi_.resize(model_->nj());
        for (int j = 0; j < model_->nj(); ++j) {
          const double q = state_.theta_rad[j];
          margin_lo_[j] = std::min(o_.limit_margin_rad, q - o_.lower_rad[j] - kLimitSlackRad);
          margin_hi_[j] = std::min(o_.limit_margin_rad, o_.upper_rad[j] - q - kLimitSlackRad);
        }
      }
      for (int j = 0; j < model_->nj(); ++j) {
        const double q = state_.theta_rad[j];
        const bool low = q < o_.lower_rad[j] + margin_lo_[j], high = q > o_.upper_rad[j] - margin_hi_[j];
        if (!low && !high) continue;
        if (why)
          *why = fmt::format("at t = {:.4g} s of {:.4g} s joint '{}' would be at {:.4g} rad, inside the {:.3g} rad "
                             "margin of its {} limit {:.4g} rad",
                             t, path.duration_s, model_->jointNames()[static_cast<std::size_t>(j)], q,
                             o_.limit_margin_rad, low ? "lower" : "upper", low ? o_.lower_rad[j] : o_.upper_rad[j]);
        return false;
      }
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
  Eigen::VectorXd margin_lo_, margin_hi_;  // per joint, from the start of the path
};

}  // namespace

WorkspaceOptions workspaceOptionsFromScenario(const scenario::Scenario& s) {
  WorkspaceOptions o;
  o.lower_rad = s.robot.lower_rad;
  o.upper_rad = s.robot.upper_rad;
  o.limit_margin_rad = s.control.limit_margin_rad;
  return o;
}

std::string explainWorkspace(std::shared_ptr<const model::Model> model, model::PointRef ee,
                             model::State robot_at_capture, GraspGeometry grasp, WorkspaceOptions options,
                             const BezierPath& path) {
  IkWorkspace ws(std::move(model), ee, std::move(robot_at_capture), grasp, std::move(options));
  std::string why;
  return ws.check(path, &why) ? std::string() : why;
}

WorkspaceCheck makeWorkspaceCheck(std::shared_ptr<const model::Model> model, model::PointRef ee,
                                  model::State robot_at_capture, GraspGeometry grasp,
                                  WorkspaceOptions options) {
  auto ws = std::make_shared<IkWorkspace>(std::move(model), ee, std::move(robot_at_capture), grasp,
                                          options);
  return [ws](const BezierPath& path) { return (*ws)(path); };
}

}  // namespace grapple::detumble

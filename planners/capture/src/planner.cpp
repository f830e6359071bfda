#include "grapple/capture/planner.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <optional>

#include "grapple/capture/iem_gradient.hpp"
#include "grapple/capture/path.hpp"

namespace grapple::capture {
namespace {

using model::Vector6d;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

// Rotation vector of R (angle * axis), robust near identity.
Eigen::Vector3d rotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

double angleBetween(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A * B.transpose()).angle();
}

using model::BaseInertiaSolver;

}  // namespace

const char* statusName(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kInaccurate: return "inaccurate";
    case Status::kJointLimit: return "joint-limit";
    case Status::kNumerical: return "numerical";
    case Status::kBadProblem: return "bad-problem";
  }
  return "?";
}

bool isPlanar(const model::Model& m, const model::State& s, Eigen::Vector3d* axis_out) {
  model::Data d(m);
  model::forwardKinematics(m, d, s);
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  for (int i = 1; i < m.bodyCount(); ++i) {
    const Eigen::Vector3d a = d.R_I[static_cast<std::size_t>(i)] * m.body(i).axis_B;
    if (i == 1) {
      axis = a.normalized();
    } else if (a.cross(axis).norm() > 1e-9) {
      return false;
    }
  }
  if (m.nj() == 0) return false;
  if (axis_out) *axis_out = axis;
  return true;
}

struct Planner::Workspace {
  explicit Workspace(const model::Model& m)
      : data(m), data_probe(m), data_pred(m), iem(m), state(m.zeroState()), probe(m.zeroState()),
        pred(m.zeroState()) {
    const int nj = m.nj();
    J_f.resize(6, nj);
    Xm.setZero(6, nj);
    grad.resize(nj);
    grad_lim.resize(nj);
    qd_task.resize(nj);
    qd_null.resize(nj);
    qd.resize(nj);
    tmp_nj.resize(nj);
    S.resize(nj, nj);
    S_llt = Eigen::LLT<Eigen::MatrixXd>(nj);
  }
  model::Data data, data_probe, data_pred;
  IemWorkspace iem;
  model::State state, probe, pred;
  Eigen::MatrixXd J_f, Jt, A;
  Eigen::Matrix<double, 6, Eigen::Dynamic> Xm;  // base twist per joint rate (-): the motion map
  Eigen::VectorXd grad, grad_lim, qd_task, qd_null, qd, tmp_nj;
  Eigen::MatrixXd S;                 // Schur complement of H_b in H (nj x nj)
  Eigen::LLT<Eigen::MatrixXd> S_llt;
};

Planner::Planner(std::shared_ptr<const model::Model> model, PlannerOptions options)
    : model_(std::move(model)), options_(options), ws_(std::make_unique<Workspace>(*model_)) {}
Planner::~Planner() = default;

namespace {

// Everything a run needs that does not depend on the gain.
struct Setup {
  TargetMotionState target_tc;
  Eigen::Vector3d p_G, p_c, v_G, u_n;  // grasp point, aim of the end-effector point (tip sphere
                                       // centre: one radius out of the target along -u_n)
  Eigen::Matrix3d R_c;
  IemTarget iem_target;
  bool planar = false;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  int rows = 3;
  model::Momentum h;
};

// End-effector velocity at first touch (path.hpp): with the grasp point plus the approach
// speed along the normal (v0 = approach speed), or the approach speed alone (capture.md §5:
// v0 = approach speed - u_n . v_tp).
Eigen::Vector3d finalVelocity(const PlannerOptions& o, const Setup& su, const Problem& p) {
  const Eigen::Vector3d v = p.approach_speed_m_s * su.u_n;
  return o.approach_velocity == ApproachVelocity::kRelativeToGraspPoint ? Eigen::Vector3d(su.v_G + v) : v;
}

std::string checkProblem(const Problem& p, const PlannerOptions& o) {
  if (!p.model) return "no robot model";
  const model::Model& m = *p.model;
  const int nj = m.nj();
  if (p.robot.theta_rad.size() != nj || p.robot.theta_dot_rad_s.size() != nj)
    return fmt::format("robot state has {} joint angles / {} rates, the model {} joints",
                       p.robot.theta_rad.size(), p.robot.theta_dot_rad_s.size(), nj);
  if (p.lower_rad.size() != nj || p.upper_rad.size() != nj) return "joint limits have the wrong size";
  for (int j = 0; j < nj; ++j) {
    if (!(p.robot.theta_rad[j] >= p.lower_rad[j] && p.robot.theta_rad[j] <= p.upper_rad[j]))
      return fmt::format("joint {} starts at {:.6g} deg, outside [{:.6g}, {:.6g}] deg", m.jointNames()[static_cast<std::size_t>(j)],
                         p.robot.theta_rad[j] * 180 / M_PI, p.lower_rad[j] * 180 / M_PI, p.upper_rad[j] * 180 / M_PI);
  }
  if (!(p.capture_time_s > p.start_time_s))
    return fmt::format("capture time {:.6g} s is not after the start {:.6g} s", p.capture_time_s, p.start_time_s);
  if (!(p.approach_speed_m_s > 0.0)) return fmt::format("approach speed {:.6g} m/s is not positive", p.approach_speed_m_s);
  if (!(p.tip_radius_m >= 0.0)) return fmt::format("tip radius {:.6g} m is negative", p.tip_radius_m);
  if (!(p.gain_rho >= 0.0)) return fmt::format("gain {:.6g} is negative", p.gain_rho);
  if (!(o.rate_hz > 0.0)) return "rate_hz must be positive";
  if (!(p.target_model.mass_kg > 0.0)) return "target mass must be positive";
  return "";
}

Setup makeSetup(const Problem& p, const PlannerOptions& o, model::Data& d) {
  Setup s;
  PropagationOptions po;
  po.max_step_s = o.target_max_step_s;
  s.target_tc = propagateTorqueFree(p.target, p.target_model.I_T_kgm2, p.capture_time_s, po);
  const Eigen::Matrix3d R_IT = s.target_tc.q_IT.toRotationMatrix();
  s.p_G = graspPosition(s.target_tc, p.target_model.p_TG_T_m);
  s.v_G = graspVelocity(s.target_tc, p.target_model.p_TG_T_m);
  s.u_n = (R_IT * p.target_model.u_n_T).normalized();
  s.p_c = s.p_G - p.tip_radius_m * s.u_n;  // the sphere's surface touches the grasp point at tc
  s.R_c = R_IT * p.target_model.q_TG.toRotationMatrix();
  s.iem_target.mass_kg = p.target_model.mass_kg;
  s.iem_target.I_t_I_kgm2 = R_IT * p.target_model.I_T_kgm2 * R_IT.transpose();
  s.iem_target.r_tp_I_m = R_IT * p.target_model.p_TG_T_m;
  s.iem_target.u_n_I = s.u_n;
  s.h = model::momentum(*p.model, d, p.robot);
  bool planar = false;
  if (p.rows != TaskRows::kFull) {
    planar = isPlanar(*p.model, p.robot, &s.axis);
    // Out-of-plane momentum would take the robot out of its plane.
    if (planar && p.rows == TaskRows::kAuto) {
      const double P_out = std::abs(s.h.P_I.dot(s.axis));
      const double L_out = (s.h.L_I - s.axis * s.h.L_I.dot(s.axis)).norm();
      if (P_out > 1e-9 || L_out > 1e-9) planar = false;
    }
    if (p.rows == TaskRows::kPlanar && !planar) planar = false;
  }
  s.planar = planar;
  s.rows = planar ? (p.task == TaskMode::kPose ? 3 : 2) : (p.task == TaskMode::kPose ? 6 : 3);
  return s;
}

}  // namespace

namespace {

// One resolved run: the resolution (resolve) and the integration (advance) of a step, over the
// planner's workspace. Split so a step can be cut into sub-steps when the null-space motion is
// fast (the per-step cap keeps its second-order effect on the end-effector below ~1e-6 m).
struct Resolver {
  const model::Model& m;
  Planner::Workspace& w;
  const PlannerOptions& o;
  const Problem& p;
  const Setup& su;
  const ApproachPath& path;
  double rho;
  bool pose;
  bool measure;
  RunResult& out;
  double feedback;  // fraction of the error removed per step
  bool limit_hit = false;
  SmallMatrix JJt{};
  Eigen::LDLT<SmallMatrix> ldlt{};
  SmallVector y{}, z{};
  Vector6d drift{Vector6d::Zero()}, b0{Vector6d::Zero()}, twist{Vector6d::Zero()};
  Eigen::Isometry3d Xe{Eigen::Isometry3d::Identity()};

  // Rates at time t for a step of length h (h = 0: the final instant, planned velocity).
  // Returns the null-space step |qd_null|_inf h before the cap; -1 on a numerical fault.
  double resolve(double t, double h) {
    model::Data& d = w.data;
    const int nj = m.nj();
    model::crba(m, d, w.state);  // kinematics and H at the current base pose and joints
    const BaseInertiaSolver hb_solver(d.H.topLeftCorner<6, 6>());
    // The generalized Jacobian under the base's motion (eq. 29; attitude held: capture.base),
    // data.X = H_b^-1 H_bm as a by-product (the analytic gradient below uses it).
    model::generalizedJacobianFromMomentum(m, d, w.state, p.end_effector, su.h, motion(), hb_solver, w.Xm, b0, w.J_f,
                                           drift);  // x_e_dot = J_f theta_dot + drift

    Xe = model::pointPose(m, d, p.end_effector);
    const PathSample ps = path.at(t, pose);
    const Eigen::Vector3d e_p = ps.p_I_m - Xe.translation();
    out.max_tracking_error_m = std::max(out.max_tracking_error_m, e_p.norm());
    for (int j = 0; j < nj; ++j) {
      out.min_joint_margin_rad = std::min({out.min_joint_margin_rad, w.state.theta_rad[j] - p.lower_rad[j],
                                           p.upper_rad[j] - w.state.theta_rad[j]});
    }
    // Task velocity: feed-forward over the step plus error feedback (K_p = feedback / dt).
    const double kp = feedback / (h > 0.0 ? h : 1.0 / o.rate_hz);
    Vector6d task = Vector6d::Zero();
    Eigen::Vector3d e_o = Eigen::Vector3d::Zero();
    if (pose) e_o = rotationVector(ps.R_IE * Xe.linear().transpose());
    if (h > 0.0) {
      const PathSample pn = path.at(t + h, pose);
      task.head<3>() = (pn.p_I_m - ps.p_I_m) / h + kp * e_p;
      if (pose) task.tail<3>() = rotationVector(pn.R_IE * ps.R_IE.transpose()) / h + kp * e_o;
    } else {
      task.head<3>() = ps.v_I_m_s + kp * e_p;
      if (pose) task.tail<3>() = ps.w_I_rad_s + kp * e_o;
    }
    task -= drift;
    w.Jt.noalias() = w.A.lazyProduct(w.J_f);
    y.noalias() = w.A * task;
    JJt.noalias() = w.Jt.lazyProduct(w.Jt.transpose());
    JJt.diagonal().array() += o.pinv_damping * o.pinv_damping;
    ldlt.compute(JJt);
    z = ldlt.solve(y);
    w.qd_task.noalias() = w.Jt.transpose() * z;            // J^+ (x_d_dot + K_p e - drift)

    w.qd_null.setZero();
    if (rho <= 0.0 || h <= 0.0) return 0.0;
    double g;
    if (o.gradient == GradientMethod::kAnalytic) {
      // x = H^-1 J_v^T u by blocks: the Schur complement S = H_m - H_bm^T H_b^-1 H_bm is
      // nj x nj and H_b^-1 H_bm (d.X) is known, so no (6+nj)-square factorization.
      d.w_nv.noalias() = d.J.topRows<3>().transpose().lazyProduct(su.u_n);
      w.S.noalias() = d.H.bottomRightCorner(nj, nj);
      w.S.noalias() -= d.H.topRightCorner(6, nj).transpose().lazyProduct(d.X);
      w.S_llt.compute(w.S);
      if (w.S_llt.info() != Eigen::Success) return -1.0;
      w.tmp_nj.noalias() = d.w_nv.tail(nj);
      w.tmp_nj.noalias() -= d.X.transpose().lazyProduct(d.w_nv.head<6>());
      w.S_llt.solveInPlace(w.tmp_nj);
      d.x_nv.tail(nj) = w.tmp_nj;
      d.x_nv.head<6>() = hb_solver.solve(d.w_nv.head<6>());
      d.x_nv.head<6>().noalias() -= d.X.lazyProduct(w.tmp_nj);
      g = iemGradientFromVelocity(m, d, w.iem, p.end_effector, su.iem_target, w.grad);
    } else {
      g = iemGradientCentral(m, w.data_probe, w.iem, w.state, p.end_effector, su.iem_target, o.fd_step_rad, w.grad);
    }
    if (!std::isfinite(g)) return -1.0;
    // Joint-limit barrier w (margin - dist)^2 / margin^2 inside the margin.
    for (int j = 0; j < nj; ++j) {
      const double mg = o.limit_margin_rad;
      const double dl = w.state.theta_rad[j] - p.lower_rad[j];
      const double du = p.upper_rad[j] - w.state.theta_rad[j];
      if (dl < mg) w.grad[j] -= 2.0 * o.limit_weight_kg * (mg - dl) / (mg * mg);
      if (du < mg) w.grad[j] += 2.0 * o.limit_weight_kg * (mg - du) / (mg * mg);
    }
    // rho (E - J^+ J)(-grad g): eq. 28 with the descent sign (capture.md §4)
    y.noalias() = w.Jt * w.grad;
    z = ldlt.solve(y);
    w.qd_null.noalias() = w.Jt.transpose() * z;
    w.qd_null -= w.grad;
    w.qd_null *= rho;
    const double step = w.qd_null.lpNorm<Eigen::Infinity>() * h;
    if (step > o.max_null_step_rad) w.qd_null *= o.max_null_step_rad / step;
    return step;
  }

  // Joint limits, then integrates joints and base over h with the rates of resolve().
  // Returns false on a numerical fault.
  bool advance(double h) {
    const int nj = m.nj();
    // Near a singularity (or out of reach) J^+ asks for huge rates: cap the step so the Euler
    // integration of joints and base stays meaningful; the path is then not tracked (reported).
    const double step = (w.qd_task + w.qd_null).lpNorm<Eigen::Infinity>() * h;
    if (step > o.max_joint_step_rad) {
      w.qd_task *= o.max_joint_step_rad / step;
      w.qd_null *= o.max_joint_step_rad / step;
    }
    // Shrink the null-space part so no joint comes within the guard of a limit; a task part
    // that needs more is clamped (reported as kJointLimit).
    double alpha = 1.0;
    for (int j = 0; j < nj; ++j) {
      const double lo = p.lower_rad[j] + o.limit_guard_rad, up = p.upper_rad[j] - o.limit_guard_rad;
      const double a = w.state.theta_rad[j] + w.qd_task[j] * h, b = w.qd_null[j] * h;
      if (a + alpha * b > up && b > 0.0) alpha = std::max(0.0, std::min(alpha, (up - a) / b));
      if (a + alpha * b < lo && b < 0.0) alpha = std::max(0.0, std::min(alpha, (lo - a) / b));
    }
    w.qd = w.qd_task + alpha * w.qd_null;
    for (int j = 0; j < nj; ++j) {
      const double lo = p.lower_rad[j] + o.limit_guard_rad, up = p.upper_rad[j] - o.limit_guard_rad;
      const double th = w.state.theta_rad[j];
      const double nt = th + w.qd[j] * h;
      if (nt > up || nt < lo) {
        const double cl = std::clamp(nt, std::min(lo, th), std::max(up, th));
        w.qd[j] = (cl - th) / h;
        limit_hit = true;
      }
    }
    if (!w.qd.allFinite()) return false;
    if (measure) {
      // End-effector after the full step vs after the task part alone, the base moving as each implies.
      w.tmp_nj = w.qd_task;
      const Eigen::Vector3d a = eeAfter(w.qd, h), b = eeAfter(w.tmp_nj, h);
      out.max_null_disturbance_m = std::max(out.max_null_disturbance_m, (a - b).norm());
    }
    integrate(w.state, w.qd, h);
    return true;
  }

  // Base twist from momentum conservation, H_b^-1 (h_b - H_bm theta_dot), integrated with
  // Heun's method (the twist at the start, from resolve(), and at the Euler-predicted end):
  // the plant integrates the true dynamics, and an explicit Euler base drifted by O(h) over a
  // long approach (3 mm at the end of the 23.6 s wang7dof approach at 100 Hz), which moved the
  // touch tens of milliseconds off the planned time. Joints: theta += qd h (qd held over h).
  void integrate(model::State& s, const Eigen::VectorXd& qd, double h) {
    twist.noalias() = b0 - w.Xm.lazyProduct(qd);
    w.pred = s;
    step(w.pred, twist, qd, h);
    const Vector6d twist_end = baseTwistAt(w.pred, qd);
    step(s, 0.5 * (twist + twist_end), qd, h);
  }

  static void step(model::State& s, const Vector6d& tw, const Eigen::VectorXd& qd, double h) {
    s.p_B_I += tw.head<3>() * h;
    const Eigen::Vector3d wdt = tw.tail<3>() * h;
    const double ang = wdt.norm();
    if (ang > 0.0) {
      s.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(ang, wdt / ang)) * s.q_IB;
      s.q_IB.normalize();
    }
    s.theta_rad += qd * h;
  }

  // H_b^-1 (h_b - H_bm qd) at state s (the system momentum su.h, taken about s's base point);
  // with the base attitude held, [(P - H_vm qd) / M; 0].
  Vector6d baseTwistAt(const model::State& s, const Eigen::VectorXd& qd) {
    model::Data& d = w.data_pred;
    model::crba(m, d, s);
    return model::baseTwistFromMomentumFromDynamics(m, d, s, su.h, motion(), qd);
  }
  model::BaseMotion motion() const {
    return p.hold_base_attitude ? model::BaseMotion::kAttitudeHeld : model::BaseMotion::kFree;
  }

  Eigen::Vector3d eeAfter(const Eigen::VectorXd& qd, double h) {
    w.probe = w.state;
    const Vector6d keep = twist;
    integrate(w.probe, qd, h);
    twist = keep;
    model::forwardKinematics(m, w.data_probe, w.probe);
    return model::pointPose(m, w.data_probe, p.end_effector).translation();
  }
};

}  // namespace

namespace {
RunResult runWith(const Problem& p, const Setup& su, double rho, bool measure, const model::Model& m,
                  Planner::Workspace& w, const PlannerOptions& o);
}  // namespace

RunResult Planner::run(const Problem& p, double rho, bool measure) {
  const std::string bad = checkProblem(p, options_);
  if (!bad.empty()) {
    RunResult out;
    out.gain_rho = rho;
    out.status = Status::kBadProblem;
    out.message = bad;
    return out;
  }
  const Setup su = makeSetup(p, options_, ws_->data);
  return runWith(p, su, rho, measure, *model_, *ws_, options_);
}

namespace {

RunResult runWith(const Problem& p, const Setup& su, double rho, bool measure, const model::Model& m,
                  Planner::Workspace& w, const PlannerOptions& o) {
  RunResult out;
  out.gain_rho = rho;
  const int nj = m.nj();
  model::Data& d = w.data;

  // Task rows A (rows x 6) on [v; w].
  w.A.setZero(su.rows, 6);
  if (su.planar) {
    const Eigen::Vector3d e1 = su.axis.unitOrthogonal();
    const Eigen::Vector3d e2 = su.axis.cross(e1);
    w.A.block<1, 3>(0, 0) = e1.transpose();
    w.A.block<1, 3>(1, 0) = e2.transpose();
    if (su.rows == 3) w.A.block<1, 3>(2, 3) = su.axis.transpose();
  } else {
    w.A.topLeftCorner(su.rows, su.rows).setIdentity();
  }
  w.Jt.resize(su.rows, nj);

  // Path from the current end-effector pose.
  w.state = p.robot;
  model::forwardKinematics(m, d, w.state);
  const Eigen::Isometry3d X0 = model::pointPose(m, d, p.end_effector);
  const Vector6d V0 = model::pointVelocity(m, d, p.end_effector);
  const Eigen::Vector3d v_f = finalVelocity(o, su, p);
  const ApproachPath path(p.start_time_s, p.capture_time_s, X0.translation(), V0.head<3>(),
                          X0.linear(), su.p_c, v_f, su.R_c, o.approach_distance_m);
  const bool pose = p.task == TaskMode::kPose;

  const double T = p.capture_time_s - p.start_time_s;
  const int N = std::max(1, static_cast<int>(std::ceil(T * o.rate_hz - 1e-9)));
  const double dt = T / N;
  Eigen::MatrixXd theta_hist(nj, N + 1), qd_hist(nj, N + 1);
  std::vector<char> cut(static_cast<std::size_t>(N) + 1, 0);  // steps the null-space motion cut
  theta_hist.col(0) = p.robot.theta_rad;
  w.state.theta_dot_rad_s.setZero();
  w.state.v_B_I.setZero();
  w.state.w_B_I.setZero();
  out.min_joint_margin_rad = std::numeric_limits<double>::infinity();

  Resolver r{m, w, o, p, su, path, rho, pose, measure, out, o.feedback_per_step};
  auto fault = [&](double t) {
    out.status = Status::kNumerical;
    out.message = fmt::format("non-finite IEM or joint rates at t = {:.6g} s", t);
    return out;
  };
  for (int k = 0; k < N; ++k) {
    const double t = p.start_time_s + k * dt;
    const double null_step = r.resolve(t, dt);
    if (null_step < 0.0) return fault(t);
    const int sub = std::min(o.max_substeps, std::max(1, static_cast<int>(std::ceil(null_step / o.max_null_step_rad - 1e-12))));
    if (sub == 1) {
      if (!r.advance(dt)) return fault(t);
    } else {  // fast null-space motion: sub-steps, each resolved anew
      const double h = dt / sub;
      for (int i = 0; i < sub; ++i) {
        if (r.resolve(t + i * h, h) < 0.0) return fault(t + i * h);
        if (!r.advance(h)) return fault(t + i * h);
      }
      cut[static_cast<std::size_t>(k)] = cut[static_cast<std::size_t>(k) + 1] = 1;
    }
    theta_hist.col(k + 1) = w.state.theta_rad;
    // The sample's rate is the rate the joints moved at over this step: the resolved rate itself
    // when the step was one, the mean of the sub-steps' rates when it was cut. Not the rate
    // resolved at dt: that one caps the null-space step at max_null_step_rad per dt, up to `sub`
    // times slower than the joints then move, and a plan whose rates disagree with its angles
    // makes the controller's Hermite interpolation swing (wang7dof-20 before this: 1.5 rad/s
    // apart at 14.7 s, joint torques of 370 N m, the end-effector speed oscillating). Nor the
    // first sub-step's: near a joint's guard the clamp puts a whole step's correction into it.
    qd_hist.col(k) = (theta_hist.col(k + 1) - theta_hist.col(k)) / dt;
  }
  // At tc: the planned velocity of first touch and the impact prediction.
  r.resolve(p.capture_time_s, 0.0);
  w.qd = w.qd_task;
  qd_hist.col(N) = w.qd;
  r.twist.noalias() = r.b0 - w.Xm * w.qd;
  w.state.theta_dot_rad_s = w.qd;
  w.state.v_B_I = r.twist.head<3>();
  w.state.w_B_I = r.twist.tail<3>();
  const Eigen::Vector3d v_e = w.J_f.topRows<3>() * w.qd + r.drift.head<3>();
  out.v0_m_s = su.u_n.dot(v_e - su.v_G);                       // eq. 22, relative normal velocity
  out.m_e_kg = model::effectiveMassFromDynamics(m, d, p.end_effector, su.u_n);  // eq. 4
  const Eigen::Vector3d x_e_final = r.Xe.translation();
  const Eigen::Matrix3d R_e_final = r.Xe.linear();

  out.steps = N;
  out.capture_state = w.state;
  out.capture_q_rad = w.state.theta_rad;
  out.final_ee_error_m = (x_e_final - su.p_c).norm();
  out.final_ee_angle_error_rad = angleBetween(R_e_final, su.R_c);
  out.iem_kg = std::isfinite(out.m_e_kg)
                   ? model::integratedEffectiveMass(out.m_e_kg, su.iem_target.mass_kg, su.iem_target.I_t_I_kgm2,
                                                    su.iem_target.r_tp_I_m, su.u_n)  // eq. 14
                   : std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(out.iem_kg) || !(out.iem_kg > 0.0)) {
    out.status = Status::kNumerical;
    out.message = "effective mass at capture is not finite";
    return out;
  }
  if (!(out.v0_m_s > 0.0)) {
    out.status = Status::kBadProblem;
    out.message = fmt::format("no impact: v0 = {:.6g} m/s", out.v0_m_s);
    return out;
  }
  out.fmax_n = contact::peakForceExact(p.contact_law, out.iem_kg, out.v0_m_s).force_n;

  // Samples: at sample_rate_hz, every step of the final approach, and tc.
  const int stride = p.sample_rate_hz > 0.0 ? std::max(1, static_cast<int>(std::lround(o.rate_hz / p.sample_rate_hz))) : 1;
  std::vector<int> idx;
  idx.reserve(static_cast<std::size_t>(N) + 1);  // one allocation, whatever N (alloc test)
  for (int k = 0; k <= N; ++k) {
    const double t = p.start_time_s + k * dt;
    // Every step of a fast null-space motion too: its joint accelerations are too large for
    // the controller's Hermite interpolation over sparse samples (a ripple at the sample rate).
    if (k % stride == 0 || t >= path.t1() - 1e-9 * T || k == N || cut[static_cast<std::size_t>(k)]) idx.push_back(k);
  }
  Trajectory& tr = out.trajectory;
  const int S = static_cast<int>(idx.size());
  tr.t_s.resize(static_cast<std::size_t>(S));
  tr.q_rad.resize(nj, S);
  tr.qd_rad_s.resize(nj, S);
  tr.qdd_rad_s2.resize(nj, S);
  for (int i = 0; i < S; ++i) {
    const int k = idx[static_cast<std::size_t>(i)];
    tr.t_s[static_cast<std::size_t>(i)] = p.start_time_s + k * dt;
    tr.q_rad.col(i) = theta_hist.col(k);
    tr.qd_rad_s.col(i) = qd_hist.col(k);
    const int ka = std::max(0, k - 1), kb = std::min(N, k + 1);
    tr.qdd_rad_s2.col(i) = (qd_hist.col(kb) - qd_hist.col(ka)) / ((kb - ka) * dt);
  }

  if (r.limit_hit) {
    out.status = Status::kJointLimit;
    out.message = "the task needed a joint beyond its limit; it was held at the limit";
  } else if (out.final_ee_error_m > o.success_tolerance_m || out.max_tracking_error_m > o.success_tolerance_m ||
             (pose && out.final_ee_angle_error_rad > M_PI / 180.0)) {
    out.status = Status::kInaccurate;
    out.message = fmt::format("end-effector ends {:.3g} m / {:.3g} deg from the grasp frame, {:.3g} m off the path at worst",
                              out.final_ee_error_m, out.final_ee_angle_error_rad * 180 / M_PI, out.max_tracking_error_m);
  }
  return out;
}

}  // namespace

PlanResult Planner::planAt(const Problem& p, RunResult* optimized) {
  PlanResult r;
  r.approach_speed_m_s = p.approach_speed_m_s;
  const std::string bad = checkProblem(p, options_);
  if (!bad.empty()) {
    r.status = Status::kBadProblem;
    r.message = bad;
    return r;
  }
  const Setup su = makeSetup(p, options_, ws_->data);
  r.target_at_capture = su.target_tc;
  r.grasp_pose_I.linear() = su.R_c;
  r.grasp_pose_I.translation() = su.p_G;
  r.grasp_velocity_I_m_s = su.v_G;
  r.u_n_I = su.u_n;
  r.planar = su.planar;
  r.task_rows = su.rows;
  r.redundancy = model_->nj() - su.rows;
  {
    model::forwardKinematics(*model_, ws_->data, p.robot);
    const Eigen::Isometry3d X0 = model::pointPose(*model_, ws_->data, p.end_effector);
    const Vector6d V0 = model::pointVelocity(*model_, ws_->data, p.end_effector);
    r.path = std::make_shared<const ApproachPath>(p.start_time_s, p.capture_time_s, X0.translation(), V0.head<3>(),
                                                  X0.linear(), su.p_c, finalVelocity(options_, su, p), su.R_c,
                                                  options_.approach_distance_m);
    r.pre_contact_point_I_m = r.path->preContactPoint();
    r.approach_start_time_s = r.path->t1();
  }
  r.optimized = optimized ? std::move(*optimized) : runWith(p, su, p.gain_rho, false, *model_, *ws_, options_);
  if (p.baseline_task && *p.baseline_task != p.task) {
    Problem b = p;  // the same path; only the task rows (and so the setup) differ
    b.task = *p.baseline_task;
    b.baseline_task.reset();
    r.baseline = runWith(b, makeSetup(b, options_, ws_->data), 0.0, false, *model_, *ws_, options_);
  } else {
    r.baseline = runWith(p, su, 0.0, false, *model_, *ws_, options_);
  }
  r.status = r.optimized.status;
  r.message = r.optimized.message;
  return r;
}

// The force-limited approach (issue 15): the largest approach speed s <= problem.approach_speed_m_s
// whose optimized run predicts a peak force fmax_n(s) <= F_lim. fmax_n is the exact peak of the
// reduced model (contact::peakForceExact) with the IEM at the run's capture configuration and
// v0 from its planned velocity at tc. That IEM depends on s too: the approach path ends with the
// velocity s u_n (+ v_G), so the resolved joint trajectory, its null-space descent and so the
// capture configuration change with s. Each evaluation here is therefore a whole optimized run
// at s: the root of fmax_n(s) = F_lim found so is the fixed point s = s_lim(M_ie(s)) itself
// (no separate outer iteration on the IEM).
// The peak grows smoothly and monotonically with v0, Hertz-like F ~ v0^(2a/(a+1)) (capture.md
// §3, eq. 23; damping only bends it), so the search works on y = ln(F / F_lim) against x = ln s:
// a first step from the scaling law, then the Illinois variant of regula falsi on the bracket,
// until a feasible point (y <= 0) is within 1e-10 of the limit (relative) or the bracket is
// 1e-9 wide in ln s. The plan's own prediction is not smooth below ~1e-5 relative on every
// scenario: on wang7dof-20 a 1e-17 change of s moves fmax_n by up to 3e-5 (the null-space descent
// near its optimum and the feedback on a nm tracking error at tc decide v0 and M_ie at that
// level), so the search then ends on the bracket width (about 15 runs there, 5 on zhang3dof), and
// returns the feasible point with the largest prediction it met (all within ~1e-8 of one speed):
// within the noise of the limit, not 1e-10. A run without impact (v0 <= 0,
// possible for an inertial approach to a closing target) counts as zero force.
PlanResult Planner::plan(const Problem& p) {
  if (!p.max_contact_force_n) return planAt(p, nullptr);
  const std::string bad = checkProblem(p, options_);
  const double f_lim = *p.max_contact_force_n;
  if (!bad.empty() || !(std::isfinite(f_lim) && f_lim > 0.0)) {
    PlanResult r;
    r.status = Status::kBadProblem;
    r.message = !bad.empty() ? bad : fmt::format("contact force limit {:.6g} N is not positive and finite", f_lim);
    return r;
  }
  constexpr double kStartSpeed = 0.2;    // m/s, first guess when the speed has no upper bound
  constexpr double kMaxSpeed = 100.0;    // m/s, the search's own bound then
  constexpr double kMinSpeed = 1e-9;     // m/s, below it the limit is deemed out of reach
  constexpr double kForceTol = 1e-10;    // relative, on the feasible end
  constexpr double kSpeedTol = 1e-9;     // bracket width in ln s (F moves ~1.2e-9 across it)
  constexpr int kMaxEvaluations = 40;
  const double s_max = std::min(p.approach_speed_m_s, kMaxSpeed);
  const double x_max = std::log(s_max);
  const double a = p.contact_law.exponent;
  const double law_slope = 2.0 * a / (a + 1.0);  // d ln F / d ln v0 of the undamped law
  constexpr double kInf = std::numeric_limits<double>::infinity();

  const Setup su = makeSetup(p, options_, ws_->data);  // the speed changes the path only
  Problem q = p;
  q.max_contact_force_n.reset();
  struct Point {
    double s = 0.0, x = 0.0, y = 0.0;  // speed, ln s, ln(F / F_lim)
    RunResult run;
  };
  int evaluations = 0;
  std::optional<RunResult> fault;
  std::optional<Point> best;  // the feasible point with the largest y
  auto eval = [&](double s) {
    Point pt;
    pt.s = s;
    pt.x = std::log(s);
    q.approach_speed_m_s = s;
    pt.run = runWith(q, su, p.gain_rho, false, *model_, *ws_, options_);
    ++evaluations;
    const bool no_impact = pt.run.status == Status::kBadProblem && !(pt.run.v0_m_s > 0.0);
    pt.y = no_impact ? -kInf : std::log(pt.run.fmax_n / f_lim);
    if (pt.run.status == Status::kNumerical || std::isnan(pt.y)) fault = pt.run;
    if (!fault && pt.y <= 0.0 && (!best || pt.y > best->y)) best = pt;
    return pt;
  };
  auto finish = [&](bool limited) {
    q.approach_speed_m_s = best->s;
    PlanResult r = planAt(q, &best->run);
    r.force_limited = limited;
    r.speed_evaluations = evaluations;
    return r;
  };
  auto failed = [&](Status st, const std::string& why) {
    PlanResult r;
    r.status = st;
    r.message = why;
    r.speed_evaluations = evaluations;
    if (fault) r.optimized = *fault;
    return r;
  };
  auto faultMessage = [&] { return "force-limited approach: " + fault->message; };

  std::optional<Point> lo, hi;  // y <= 0 and y > 0
  {
    Point pt = eval(std::isfinite(p.approach_speed_m_s) ? s_max : kStartSpeed);
    if (fault) return failed(Status::kNumerical, faultMessage());
    if (pt.y <= 0.0 && pt.s >= s_max) return finish(false);  // the upper bound decides
    (pt.y <= 0.0 ? lo : hi) = std::move(pt);
  }
  // Bracket the root: steps of the scaling law (or the secant through the last two points).
  double last_x = 0.0, last_y = 0.0;
  bool have_last = false;
  while (!(lo && hi)) {
    if (evaluations >= kMaxEvaluations)
      return failed(Status::kBadProblem, fmt::format("force-limited approach: no speed bracket in {} runs", evaluations));
    const Point& cur = lo ? *lo : *hi;
    double slope = law_slope;
    if (have_last && std::isfinite(cur.y) && std::isfinite(last_y) && cur.x != last_x) {
      const double sec = (cur.y - last_y) / (cur.x - last_x);
      if (sec > 0.1 * law_slope) slope = sec;
    }
    double x = std::isfinite(cur.y) ? cur.x - cur.y / slope : cur.x + 1.0;
    // At least 1 % and at most a factor e per step, inside the bounds.
    x = lo ? std::clamp(x, cur.x + 0.01, cur.x + 1.0) : std::clamp(x, cur.x - 1.0, cur.x - 0.01);
    if (x < std::log(kMinSpeed))
      return failed(Status::kBadProblem,
                    fmt::format("contact force limit {:.6g} N cannot be met: {:.6g} N at approach speed {:.3g} m/s",
                                f_lim, cur.run.fmax_n, cur.s));
    last_x = cur.x;
    last_y = cur.y;
    have_last = true;
    Point pt = eval(x >= x_max ? s_max : std::exp(x));
    if (fault) return failed(Status::kNumerical, faultMessage());
    if (pt.y <= 0.0 && pt.s >= s_max) return finish(false);
    (pt.y <= 0.0 ? lo : hi) = std::move(pt);
  }
  // Illinois: regula falsi on (x, y), halving the y of an end kept twice in a row.
  double ylo = lo->y, yhi = hi->y;
  int side = 0;  // which end moved last: -1 lo, +1 hi
  while (best->y < -kForceTol && hi->x - lo->x > kSpeedTol && evaluations < kMaxEvaluations) {
    double x = 0.5 * (lo->x + hi->x);
    if (std::isfinite(ylo) && std::isfinite(yhi)) {
      const double xf = lo->x - ylo * (hi->x - lo->x) / (yhi - ylo);
      if (xf > lo->x && xf < hi->x) x = xf;
    }
    Point pt = eval(std::exp(x));
    if (fault) return failed(Status::kNumerical, faultMessage());
    if (pt.y <= 0.0) {
      lo = std::move(pt);
      ylo = lo->y;
      if (side == -1) yhi *= 0.5;
      side = -1;
    } else {
      hi = std::move(pt);
      yhi = hi->y;
      if (side == +1) ylo *= 0.5;
      side = +1;
    }
  }
  return finish(true);
}

PlanResult plan(const Problem& problem, const PlannerOptions& options) {
  Planner planner(problem.model, options);
  return planner.plan(problem);
}

}  // namespace grapple::capture

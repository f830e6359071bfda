// The Bullet plant: world set-up, stepping with contact sub-steps, our contact law, the latch.
#include "grapple/plant/plant.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <grapple/bullet/convert.hpp>
#include <grapple/bullet/multibody.hpp>

namespace grapple::plant {
namespace {

using bullet::bt;
using bullet::btm;
using bullet::eig;
using bullet::eigm;
bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

std::string checkActuation(const Actuation& a, int nj) {
  if (a.joint_torque_Nm.size() != nj) {
    return "joint_torque_Nm has " + std::to_string(a.joint_torque_Nm.size()) + " values, the robot has " +
           std::to_string(nj) + " joints";
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(a.base_force_I_N[i])) return "base_force_I_N[" + std::to_string(i) + "] is " + num(a.base_force_I_N[i]);
    if (!std::isfinite(a.base_torque_I_Nm[i]))
      return "base_torque_I_Nm[" + std::to_string(i) + "] is " + num(a.base_torque_I_Nm[i]);
  }
  for (int j = 0; j < nj; ++j) {
    if (!std::isfinite(a.joint_torque_Nm[j])) return "joint_torque_Nm[" + std::to_string(j) + "] is " + num(a.joint_torque_Nm[j]);
  }
  return "";
}

struct Plant::Bt {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::unique_ptr<btMultiBody> mb;
  std::unique_ptr<btSphereShape> link_shape;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::unique_ptr<btConvexShape> target_shape;  // in T axes, at the CoM (used by GJK only)
  std::unique_ptr<btRigidBody> rb;
  std::unique_ptr<btSphereShape> tip_shape;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  std::unique_ptr<btMultiBodyFixedConstraint> latch;
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  Eigen::Matrix3d Q_t = Eigen::Matrix3d::Identity();  // target principal frame in T (R_TP)
  double m_t = 0;
  Eigen::Matrix3d I_t_T = Eigen::Matrix3d::Zero();

  ~Bt() {
    if (latch) world.removeMultiBodyConstraint(latch.get());
    for (auto& c : limits) world.removeMultiBodyConstraint(c.get());
    if (rb) world.removeRigidBody(rb.get());
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    if (mb) world.removeMultiBody(mb.get());
  }
  Eigen::Matrix3d R_IT() const { return eigm(rb->getCenterOfMassTransform().getBasis()) * Q_t.transpose(); }
};

Plant::Plant(const scenario::Scenario& s, const PlantOptions& o)
    : scenario_(s), model_(s.robot.model), options_(o), bt_(std::make_unique<Bt>()) {
  if (!model_) throw PlantError("plant: the scenario has no robot model");
  const model::Model& m = *model_;
  dt_s_ = o.dt_s > 0 ? o.dt_s : s.sim.dt_s;
  substep_s_ = o.substep_s > 0 ? o.substep_s : s.contact.substep_s;
  if (!(std::isfinite(dt_s_) && dt_s_ > 0) || !(std::isfinite(substep_s_) && substep_s_ > 0) || substep_s_ > dt_s_) {
    throw PlantError("plant: need 0 < substep_s <= dt_s, got substep_s " + num(substep_s_) + ", dt_s " + num(dt_s_));
  }
  latch_enabled_ = o.latch.value_or(s.contact.latch);
  data_ = std::make_unique<model::Data>(m);
  ee_ = s.robot.endEffector();
  const scenario::TipSphere tip = scenario::tipSphere(s);
  tip_ = tip.centre;
  tip_radius_m_ = tip.radius_m;
  if (!(tip_radius_m_ > 0)) throw PlantError("plant: tip sphere radius must be > 0, got " + num(tip_radius_m_));

  Bt& b = *bt_;
  bullet::configureWorldForOrbit(b.world);
  // The constraints (joint limits, the latch) are solved by Gauss-Seidel sweeps until the
  // squared impulse change of a sweep is below 1e-20 (N s)^2, at most 1000 sweeps. A fixed 30
  // sweeps do not converge across a latch of a heavy target on a light tool link (Zhang's 200 kg
  // on an 8 kg link: joint response to a torque 3 % off the rigid pair's, and the 100 Hz
  // coordination control went unstable on it); converged, it is the rigid pair's to 1e-7
  // (tests/sim/plant/plant_test.cpp). Bullet's MLCP solver (Dantzig) was 1.6 % off there.
  b.world.getSolverInfo().m_numIterations = 1000;
  b.world.getSolverInfo().m_leastSquaresResidualThreshold = 1e-20;
  b.mb = bullet::buildMultiBody(m);
  b.world.addMultiBody(b.mb.get());
  // Colliders that collide with nothing (filter group and mask 0): Bullet solves multibody
  // constraints (joint limits, latch) per simulation island, and only bodies with colliders
  // have one; a constraint on a collider-less link gets island -1 and is silently skipped.
  b.link_shape = std::make_unique<btSphereShape>(0.01);
  for (int l = -1; l < m.nj(); ++l) {
    auto col = std::make_unique<btMultiBodyLinkCollider>(b.mb.get(), l);
    col->setCollisionShape(b.link_shape.get());
    col->setActivationState(DISABLE_DEACTIVATION);
    b.world.addCollisionObject(col.get(), 0, 0);
    if (l < 0) {
      b.mb->setBaseCollider(col.get());
    } else {
      b.mb->getLink(l).m_collider = col.get();
    }
    b.colliders.push_back(std::move(col));
  }
  // Joint limits (scenario's effective limits; infinite ones need none).
  for (int j = 0; j < m.nj(); ++j) {
    const double lo = s.robot.lower_rad[j], hi = s.robot.upper_rad[j];
    if (std::isfinite(lo) && std::isfinite(hi)) {
      auto c = std::make_unique<btMultiBodyJointLimitConstraint>(b.mb.get(), j, lo, hi);
      b.world.addMultiBodyConstraint(c.get());
      b.limits.push_back(std::move(c));
    }
  }
  // Target: a free rigid body in its principal frame P (Bullet takes diagonal inertias).
  const scenario::Target& t = s.target;
  b.m_t = t.truth.mass_kg;
  b.I_t_T = t.truth.I_kgm2;
  model::Inertia tin;
  tin.mass_kg = b.m_t;
  tin.I_c_kgm2 = b.I_t_T;
  b.Q_t = bullet::principalFrame(tin);
  const Eigen::Matrix3d D = b.Q_t.transpose() * b.I_t_T * b.Q_t;
  if (t.shape.kind == scenario::ShapeKind::kBox) {
    auto box = std::make_unique<btBoxShape>(bt(0.5 * t.shape.box_size_m));
    // Small margin: Bullet rounds box edges by it; faces stay exact.
    box->setMargin(std::min(0.005, 0.1 * t.shape.box_size_m.minCoeff()));
    b.target_shape = std::move(box);
  } else {
    b.target_shape = std::make_unique<btSphereShape>(t.shape.sphere_radius_m);
  }
  btRigidBody::btRigidBodyConstructionInfo info(b.m_t, nullptr, b.target_shape.get(),
                                                btVector3(D(0, 0), D(1, 1), D(2, 2)));
  info.m_linearDamping = 0;
  info.m_angularDamping = 0;
  info.m_linearSleepingThreshold = 0;
  info.m_angularSleepingThreshold = 0;
  b.rb = std::make_unique<btRigidBody>(info);
  b.rb->setActivationState(DISABLE_DEACTIVATION);
  b.rb->setFlags(BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
  // Our contact law is the only response: Bullet's is off (and nothing else can collide: the
  // multibody carries no colliders and the tip sphere is not in the world).
  b.rb->setCollisionFlags(b.rb->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
  b.world.addRigidBody(b.rb.get());
  b.rb->setGravity(btVector3(0, 0, 0));
  b.tip_shape = std::make_unique<btSphereShape>(tip_radius_m_);

  tau_gen_ = Eigen::VectorXd::Zero(m.nv());
  act_.joint_torque_Nm = Eigen::VectorXd::Zero(m.nj());
  state_ = m.zeroState();
  robot_.state = m.zeroState();
  robot_.tau_applied_Nm = Eigen::VectorXd::Zero(m.nj());
  robot_.at_limit.assign(static_cast<std::size_t>(m.nj()), 0);
  at_limit_prev_.assign(static_cast<std::size_t>(m.nj()), 0);
  episodes_.reserve(16);
  if (o.trace_slots < 1) throw PlantError("plant: trace_slots must be >= 1, got " + std::to_string(o.trace_slots));
  traces_.resize(static_cast<std::size_t>(o.trace_slots));
  for (ContactTrace& tr : traces_) {
    for (std::vector<double>* v : {&tr.t_s, &tr.penetration_m, &tr.rate_m_s, &tr.force_n}) v->reserve(o.trace_capacity);
  }

  setRobotState(s.robot.initialState());
  setTargetState(t.p_T_I_m, t.q_IT, t.v_T_I_m_s, t.w_T_I_rad_s);
}

Plant::~Plant() = default;

void Plant::setRobotState(const model::State& st) {
  if (latched_) throw PlantError("plant: setRobotState after the latch closed");
  try {
    model_->checkState(st);
  } catch (const model::ModelError& e) {
    throw PlantError(std::string("plant: setRobotState: ") + e.what());
  }
  bullet::setMultiBodyState(*bt_->mb, *model_, st);
  contact_.evaluated = false;
  updateLimits();
  limit_hits_ = 0;
  resyncExpected();
}

void Plant::setTargetState(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, const Eigen::Vector3d& v,
                           const Eigen::Vector3d& w) {
  if (latched_) throw PlantError("plant: setTargetState after the latch closed");
  if (!finite3(p) || !finite3(v) || !finite3(w) || !q.coeffs().allFinite() || q.norm() < 0.5) {
    throw PlantError("plant: setTargetState: non-finite pose/twist or a zero quaternion");
  }
  const Eigen::Matrix3d R_IP = q.normalized().toRotationMatrix() * bt_->Q_t;
  bt_->rb->setCenterOfMassTransform(btTransform(btm(R_IP), bt(p)));
  bt_->rb->setLinearVelocity(bt(v));
  bt_->rb->setAngularVelocity(bt(w));
  w_T_T_prev_ = q.normalized().toRotationMatrix().transpose() * w;
  target_.euler_torque_T_Nm.setZero();
  contact_.evaluated = false;
  resyncExpected();
}

void Plant::setActuation(const Actuation& a) {
  const std::string why = checkActuation(a, model_->nj());
  if (!why.empty()) throw PlantError("plant: actuation rejected: " + why);
  act_.base_force_I_N = a.base_force_I_N;
  act_.base_torque_I_Nm = a.base_torque_I_Nm;
  act_.joint_torque_Nm = a.joint_torque_Nm;
}

void Plant::zeroActuation() {
  act_.base_force_I_N.setZero();
  act_.base_torque_I_Nm.setZero();
  act_.joint_torque_Nm.setZero();
}

// Contact geometry (Bullet GJK/EPA between the tip sphere and the target shape) and the law.
void Plant::evaluateContact() {
  const model::Model& m = *model_;
  bullet::getMultiBodyState(*bt_->mb, m, state_);
  model::forwardKinematics(m, *data_, state_);
  const Eigen::Isometry3d X_tip = model::pointPose(m, *data_, tip_);
  const model::Vector6d V_tip = model::pointVelocity(m, *data_, tip_);
  const btTransform& X_P = bt_->rb->getCenterOfMassTransform();
  const Eigen::Vector3d p_T = eig(X_P.getOrigin());
  const Eigen::Matrix3d R_IT = bt_->R_IT();

  btGjkPairDetector gjk(bt_->tip_shape.get(), bt_->target_shape.get(), &bt_->simplex, &bt_->epa);
  btGjkPairDetector::ClosestPointInput in;
  in.m_transformA = btTransform(btMatrix3x3::getIdentity(), bt(X_tip.translation()));
  in.m_transformB = btTransform(btm(R_IT), bt(p_T));
  btPointCollector out;
  gjk.getClosestPoints(in, out, nullptr);
  ContactSample& c = contact_;
  c.evaluated = true;
  if (!out.m_hasResult) {  // GJK failed (degenerate): treat as far away
    c.gap_m = 1e30;
    c.penetration_m = 0;
    c.rate_m_s = 0;
    c.force_n = 0;
    return;
  }
  c.gap_m = out.m_distance;
  c.normal_I = eig(out.m_normalOnBInWorld).normalized();  // target -> tip
  c.point_I = eig(out.m_pointInWorld);                    // on the target
  c.penetration_m = std::max(0.0, -c.gap_m);
  const Eigen::Vector3d v_tip = V_tip.head<3>() + V_tip.tail<3>().cross(c.point_I - X_tip.translation());
  const Eigen::Vector3d v_tgt = eig(bt_->rb->getLinearVelocity()) +
                                eig(bt_->rb->getAngularVelocity()).cross(c.point_I - p_T);
  c.rate_m_s = c.normal_I.dot(v_tgt - v_tip);  // d_dot = -d(gap)/dt
  c.force_n = 0;
}

void Plant::worldStep(double h, bool with_contact) {
  const model::Model& m = *model_;
  Bt& b = *bt_;
  bullet::getMultiBodyState(*b.mb, m, state_);
  b.mb->clearForcesAndTorques();
  b.rb->clearForces();
  tau_gen_.head<3>() = act_.base_force_I_N;
  tau_gen_.segment<3>(3) = act_.base_torque_I_Nm;
  tau_gen_.tail(m.nj()) = act_.joint_torque_Nm;
  bullet::addGeneralizedForces(*b.mb, m, state_, tau_gen_);
  // External impulses of this step, for the momentum bookkeeping (force at p_B, torque n_B).
  imp_r_P_ = act_.base_force_I_N * h;
  imp_r_L_ = (state_.p_B_I.cross(act_.base_force_I_N) + act_.base_torque_I_Nm) * h;
  imp_t_P_.setZero();
  imp_t_L_.setZero();

  if (with_contact && !latched_) {
    evaluateContact();  // also runs FK on the current state (data_)
    ContactSample& c = contact_;
    const double d = c.penetration_m;
    ContactEpisode* ep = (!episodes_.empty() && episodes_.back().active) ? &episodes_.back() : nullptr;
    if (d > 0 && !ep) {
      ContactEpisode e;
      e.id = static_cast<std::uint32_t>(episodes_.size() + 1);
      e.active = true;
      e.start_time_s = time_s_;
      e.onset_velocity_m_s = c.rate_m_s;
      e.lambda = contact::hysteresisDamping(law(), std::max(c.rate_m_s, options_.min_onset_velocity_m_s));  // eq. 22
      episodes_.push_back(e);
      ep = &episodes_.back();
      trace_ = &traces_[(e.id - 1) % traces_.size()];
      trace_->episode_id = e.id;
      trace_->substeps = 0;
      for (std::vector<double>* v : {&trace_->t_s, &trace_->penetration_m, &trace_->rate_m_s, &trace_->force_n}) {
        v->clear();  // keeps the capacity
      }
    }
    if (ep && d <= 0) {  // separation
      ep->active = false;
      ep->end_time_s = time_s_;
      ep->exit_rate_m_s = c.rate_m_s;
      ep = nullptr;
    }
    if (ep) {
      // Maximum compression: d_dot back to zero -> the latch closes (capture.md §3, mission.md).
      if (latch_enabled_ && c.rate_m_s <= 0.0 && ep->duration_s > 0.0) {
        closeLatch();
        ep->active = false;
        ep->ended_by_latch = true;
        ep->end_time_s = time_s_;
        ep->exit_rate_m_s = c.rate_m_s;
      } else {
        c.force_n = contact::contactForce(law(), ep->lambda, d, c.rate_m_s);  // eq. 15
        const Eigen::Vector3d f_tip = c.force_n * c.normal_I;
        // On the tip's body at the contact point: force at the body CoM plus its moment.
        const int body = tip_.body;
        const Eigen::Vector3d c_body = data_->c_I[static_cast<std::size_t>(body)];
        const Eigen::Vector3d n_body = (c.point_I - c_body).cross(f_tip);
        if (body == 0) {
          b.mb->addBaseForce(bt(f_tip));
          b.mb->addBaseTorque(bt(n_body));
        } else {
          b.mb->addLinkForce(body - 1, bt(f_tip));
          b.mb->addLinkTorque(body - 1, bt(n_body));
        }
        const Eigen::Vector3d p_T = eig(b.rb->getCenterOfMassPosition());
        b.rb->applyForce(bt(-f_tip), bt(c.point_I - p_T));
        imp_r_P_ += f_tip * h;
        imp_r_L_ += c.point_I.cross(f_tip) * h;
        imp_t_P_ -= f_tip * h;
        imp_t_L_ -= c.point_I.cross(f_tip) * h;
        if (c.force_n > ep->peak_force_n) {
          ep->peak_force_n = c.force_n;
          ep->peak_time_s = time_s_;
        }
        ep->impulse_n_s += c.force_n * h;
        ContactTrace& tr = *trace_;
        ++tr.substeps;
        if (tr.t_s.size() < options_.trace_capacity) {  // within the reserved capacity: no allocation
          tr.t_s.push_back(time_s_);
          tr.penetration_m.push_back(d);
          tr.rate_m_s.push_back(c.rate_m_s);
          tr.force_n.push_back(c.force_n);
        }
        ep->duration_s += h;
        ep->max_penetration_m = std::max(ep->max_penetration_m, d);
      }
    }
  }
  b.world.stepSimulation(h, 0, h);
  b.mb->clearForcesAndTorques();
  b.rb->clearForces();
  time_s_ += h;
  project(h);
}

void Plant::robotInvariants(Invariants& o, bool with_target) {
  const model::Model& m = *model_;
  bullet::getMultiBodyState(*bt_->mb, m, state_);
  model::forwardKinematics(m, *data_, state_);
  const model::Data& d = *data_;
  o.M = 0;
  o.c.setZero();
  o.P.setZero();
  o.L_O.setZero();
  o.I_c.setZero();
  for (int i = 0; i < m.bodyCount(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const model::Inertia& in = m.body(i).inertia;
    const Eigen::Vector3d w = d.V[k].tail<3>();
    const Eigen::Vector3d v_c = d.V[k].head<3>() + w.cross(d.c_I[k] - state_.p_B_I);
    o.M += in.mass_kg;
    o.c += in.mass_kg * d.c_I[k];
    o.P += in.mass_kg * v_c;
    o.L_O += d.R_I[k] * in.I_c_kgm2 * d.R_I[k].transpose() * w + d.c_I[k].cross(in.mass_kg * v_c);
  }
  Invariants t;
  if (with_target) {
    targetInvariants(t);
    o.c += t.M * t.c;
    o.M += t.M;
    o.P += t.P;
    o.L_O += t.L_O;
  }
  o.c /= o.M;
  for (int i = 0; i < m.bodyCount(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const model::Inertia& in = m.body(i).inertia;
    const Eigen::Vector3d r = d.c_I[k] - o.c;
    o.I_c += d.R_I[k] * in.I_c_kgm2 * d.R_I[k].transpose() +
             in.mass_kg * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  if (with_target) {
    const Eigen::Vector3d r = t.c - o.c;
    o.I_c += t.I_c + t.M * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
}

void Plant::targetInvariants(Invariants& o) const {
  const Eigen::Matrix3d R = bt_->R_IT();
  o.M = bt_->m_t;
  o.c = eig(bt_->rb->getCenterOfMassPosition());
  o.P = o.M * eig(bt_->rb->getLinearVelocity());
  o.I_c = R * bt_->I_t_T * R.transpose();
  o.L_O = o.I_c * eig(bt_->rb->getAngularVelocity()) + o.c.cross(o.P);
}

void Plant::resyncExpected() {
  robotInvariants(exp_r_, latched_);
  targetInvariants(exp_t_);
}

// Momentum projection (PlantOptions::conserve_momentum): a rigid-body velocity field
// dv + dw x (x - c) and a translation dc added to a free system change its momentum by
// [M dv; M c x dv + I_c dw] (about I's origin) and its CoM by dc, nothing else.
void Plant::project(double h) {
  if (!options_.conserve_momentum) return;
  Bt& b = *bt_;
  auto correct = [&](Invariants& exp, const Invariants& now, bool robot, bool target) {
    exp.c += h * exp.P / exp.M;  // semi-implicit Euler of the CoM, as Bullet moves bodies
    const Eigen::Vector3d dc = exp.c - now.c;
    const Eigen::Vector3d dP = exp.P - now.P;
    const Eigen::Vector3d dL = exp.L_O - (now.L_O + dc.cross(now.P));  // after the translation
    const Eigen::Vector3d dv = dP / exp.M;
    const Eigen::Vector3d dw = now.I_c.ldlt().solve(dL - exp.c.cross(dP));
    max_corr_.linear_N_s = std::max(max_corr_.linear_N_s, dP.norm());
    max_corr_.angular_N_m_s = std::max(max_corr_.angular_N_m_s, dL.norm());
    max_corr_.com_m = std::max(max_corr_.com_m, dc.norm());
    if (robot) {
      const Eigen::Vector3d c_base = eig(b.mb->getBasePos()) + dc;
      b.mb->setBasePos(bt(c_base));
      b.mb->setBaseVel(b.mb->getBaseVel() + bt(dv + dw.cross(c_base - exp.c)));
      b.mb->setBaseOmega(b.mb->getBaseOmega() + bt(dw));
    }
    if (target) {
      btTransform X = b.rb->getCenterOfMassTransform();
      const Eigen::Vector3d c_t = eig(X.getOrigin()) + dc;
      X.setOrigin(bt(c_t));
      b.rb->setCenterOfMassTransform(X);
      b.rb->setLinearVelocity(b.rb->getLinearVelocity() + bt(dv + dw.cross(c_t - exp.c)));
      b.rb->setAngularVelocity(b.rb->getAngularVelocity() + bt(dw));
    }
  };
  exp_r_.P += imp_r_P_;
  exp_r_.L_O += imp_r_L_;
  robotInvariants(now_, latched_);
  correct(exp_r_, now_, true, latched_);
  if (!latched_) {
    exp_t_.P += imp_t_P_;
    exp_t_.L_O += imp_t_L_;
    targetInvariants(now_);
    correct(exp_t_, now_, false, true);
  }
}

void Plant::closeLatch() {
  // The latch is rigid from this instant: first the capture impulse (the momentum exchange that
  // makes the tip body and the target move as one, conserving the system's momentum), then a
  // fixed constraint that keeps the relative pose of this instant.
  Bt& b = *bt_;
  const int body = tip_.body;
  const Eigen::Vector3d p = contact_.point_I;  // the latch point (on the target surface)
  applyLatchImpulse(p);
  // Frames from Bullet's own transforms of this instant (style: no re-derived principal frames).
  // btMultiBodyFixedConstraint maps frameInB of a rigid body as frameInB^T R_IB but frameInA of
  // a link as R_IA frameInA; with frameInB = E the constrained frame is the target's, and
  // frameInA is that frame in link A's axes, so the two coincide now and stay together.
  const btMatrix3x3 R_IB = b.rb->getCenterOfMassTransform().getBasis();
  btMatrix3x3 frame_A;
  for (int k = 0; k < 3; ++k) {
    const btVector3 col = b.mb->worldDirToLocal(body - 1, R_IB.getColumn(k));
    for (int r = 0; r < 3; ++r) frame_A[r][k] = col[r];
  }
  const btVector3 pivot_A = b.mb->worldPosToLocal(body - 1, bt(p));
  const btVector3 pivot_B = b.rb->getCenterOfMassTransform().inverse() * bt(p);
  b.latch = std::make_unique<btMultiBodyFixedConstraint>(b.mb.get(), body - 1, b.rb.get(), pivot_A, pivot_B, frame_A,
                                                          btMatrix3x3::getIdentity());
  b.latch->setMaxAppliedImpulse(1e12);
  b.world.addMultiBodyConstraint(b.latch.get());
  latched_ = true;
  resyncExpected();  // one system from now on
  CaptureRecord rec;
  rec.time_s = time_s_;
  rec.robot = robot();
  rec.target = target();
  rec.X_EG = rec.robot.X_IE.inverse() * rec.target.X_IG;
  rec.impulse_I = latch_impulse_I_;
  capture_ = rec;
}

// Capture impulse (rigid latch, frictionless bodies otherwise free): a wrench Lambda = [f; n] at
// p on the tip body, its opposite on the target, such that afterwards the tip body's twist at p
// equals the target's: (J H^-1 J^T + G M_t^-1 G^T) Lambda = -(J phi_dot - G x_t), J the tip
// body's 6 x nv Jacobian at p (our model, base free), G = [[E, -[r]x], [0, E]] the target twist
// at p from [v_t; w_t], r = p - c_t, M_t = diag(m_t E, I_t). An internal impulse: the system's
// momentum is unchanged (to rounding).
void Plant::applyLatchImpulse(const Eigen::Vector3d& p) {
  const model::Model& m = *model_;
  Bt& b = *bt_;
  bullet::getMultiBodyState(*b.mb, m, state_);
  model::crba(m, *data_, state_);
  model::PointRef at;
  at.body = tip_.body;
  const std::size_t k = static_cast<std::size_t>(tip_.body);
  at.p_body_m = data_->R_I[k].transpose() * (p - data_->p_I[k]);
  Eigen::MatrixXd J(6, m.nv());
  model::pointJacobian(m, *data_, at, J);
  Eigen::VectorXd phi_dot(m.nv());
  phi_dot << state_.v_B_I, state_.w_B_I, state_.theta_dot_rad_s;
  const Eigen::LLT<Eigen::MatrixXd> llt(data_->H);
  const Eigen::MatrixXd HiJt = llt.solve(J.transpose());
  const Eigen::Vector3d c_t = eig(b.rb->getCenterOfMassPosition());
  const Eigen::Vector3d v_t = eig(b.rb->getLinearVelocity());
  const Eigen::Vector3d w_t = eig(b.rb->getAngularVelocity());
  const Eigen::Matrix3d R = b.R_IT();
  const Eigen::Matrix3d Iinv_I = R * b.I_t_T.inverse() * R.transpose();
  const Eigen::Vector3d r = p - c_t;
  Eigen::Matrix3d rx;
  rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  model::Matrix6d G = model::Matrix6d::Identity();
  G.topRightCorner<3, 3>() = -rx;
  model::Matrix6d Minv = model::Matrix6d::Zero();
  Minv.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() / b.m_t;
  Minv.bottomRightCorner<3, 3>() = Iinv_I;
  model::Vector6d x_t;
  x_t << v_t, w_t;
  const model::Matrix6d A = J * HiJt + G * Minv * G.transpose();
  const model::Vector6d rel = J * phi_dot - G * x_t;
  const model::Vector6d lambda = A.ldlt().solve(-rel);
  latch_impulse_I_ = lambda;
  phi_dot += HiJt * lambda;
  const model::Vector6d dx_t = -Minv * G.transpose() * lambda;
  state_.v_B_I = phi_dot.head<3>();
  state_.w_B_I = phi_dot.segment<3>(3);
  state_.theta_dot_rad_s = phi_dot.tail(m.nj());
  bullet::setMultiBodyState(*b.mb, m, state_);
  b.rb->setLinearVelocity(bt(v_t + dx_t.head<3>()));
  b.rb->setAngularVelocity(bt(w_t + dx_t.tail<3>()));
}

void Plant::updateLimits() {
  bullet::getMultiBodyState(*bt_->mb, *model_, state_);
  const Eigen::VectorXd& lo = scenario_.robot.lower_rad;
  const Eigen::VectorXd& hi = scenario_.robot.upper_rad;
  for (int j = 0; j < model_->nj(); ++j) {
    const double th = state_.theta_rad[j];
    const std::uint8_t at = (th <= lo[j] + 1e-4 || th >= hi[j] - 1e-4) ? 1 : 0;
    if (at && !at_limit_prev_[static_cast<std::size_t>(j)]) ++limit_hits_;
    at_limit_prev_[static_cast<std::size_t>(j)] = at;
  }
}

bool Plant::step(double duration_s) {
  if (!fault_.empty()) return false;
  if (!(std::isfinite(duration_s) && duration_s > 0)) {
    throw PlantError("plant: step duration must be > 0, got " + num(duration_s));
  }
  const long n = std::max(1L, std::lround(duration_s / dt_s_));
  const long nsub = static_cast<long>(std::ceil(dt_s_ / substep_s_ - 1e-9));
  const double h = dt_s_ / static_cast<double>(nsub);
  for (long k = 0; k < n; ++k) {
    bool sub = false;
    if (!latched_) {
      evaluateContact();
      const bool active = !episodes_.empty() && episodes_.back().active;
      sub = active || contact_.gap_m <= 0.0 ||
            contact_.gap_m < options_.lookahead * std::max(0.0, contact_.rate_m_s) * dt_s_ + options_.gap_margin_m;
    }
    if (sub) {
      for (long i = 0; i < nsub; ++i) worldStep(h, true);
      contact_substeps_ += static_cast<std::uint64_t>(nsub);
    } else {
      worldStep(dt_s_, false);
      contact_.force_n = 0;
    }
    ++internal_steps_;
    // Euler torque of the target, differencing the body rates over this internal step.
    const Eigen::Matrix3d R_IT = bt_->R_IT();
    const Eigen::Vector3d w_T_T = R_IT.transpose() * eig(bt_->rb->getAngularVelocity());
    const Eigen::Vector3d w_mid = 0.5 * (w_T_T + w_T_T_prev_);
    const Eigen::Matrix3d& I = bt_->I_t_T;
    target_.euler_torque_T_Nm = I * (w_T_T - w_T_T_prev_) / dt_s_ + w_mid.cross(I * w_mid);
    w_T_T_prev_ = w_T_T;
    updateLimits();
    if (!state_.p_B_I.allFinite() || !state_.theta_rad.allFinite() || !state_.theta_dot_rad_s.allFinite() ||
        !w_T_T.allFinite() || !eig(bt_->rb->getCenterOfMassPosition()).allFinite()) {
      fault_ = "plant: non-finite state at t = " + num(time_s_) + " s (numerical fault)";
      return false;
    }
  }
  return true;
}

const RobotMeasurement& Plant::robot() {
  const model::Model& m = *model_;
  RobotMeasurement& r = robot_;
  bullet::getMultiBodyState(*bt_->mb, m, r.state);
  model::forwardKinematics(m, *data_, r.state);
  r.X_IE = model::pointPose(m, *data_, ee_);
  r.V_E = model::pointVelocity(m, *data_, ee_);
  r.tau_applied_Nm = act_.joint_torque_Nm;
  r.at_limit = at_limit_prev_;
  const Eigen::Vector3d c_r = model::centerOfMass(m, *data_, r.state);
  const model::Momentum h = model::momentum(m, *data_, r.state);
  if (!latched_) {
    r.com_I = c_r;
    r.P_I = h.P_I;
    r.L_I = h.L_I;
  } else {
    const double M = m.totalMass_kg(), mt = bt_->m_t;
    const Eigen::Vector3d c_t = eig(bt_->rb->getCenterOfMassPosition());
    const Eigen::Vector3d v_t = eig(bt_->rb->getLinearVelocity());
    const Eigen::Vector3d w_t = eig(bt_->rb->getAngularVelocity());
    const Eigen::Matrix3d R = bt_->R_IT();
    r.com_I = (M * c_r + mt * c_t) / (M + mt);
    r.P_I = h.P_I + mt * v_t;
    r.L_I = h.L_I + (c_r - r.com_I).cross(h.P_I) + R * bt_->I_t_T * R.transpose() * w_t +
            (c_t - r.com_I).cross(mt * v_t);
  }
  return r;
}

const TargetMeasurement& Plant::target() {
  TargetMeasurement& t = target_;
  const Eigen::Matrix3d R = bt_->R_IT();
  t.X_IT = Eigen::Isometry3d::Identity();
  t.X_IT.linear() = R;
  t.X_IT.translation() = eig(bt_->rb->getCenterOfMassPosition());
  t.v_T_I = eig(bt_->rb->getLinearVelocity());
  t.w_T_I = eig(bt_->rb->getAngularVelocity());
  Eigen::Isometry3d X_TG = Eigen::Isometry3d::Identity();
  X_TG.linear() = scenario_.target.q_TG.normalized().toRotationMatrix();
  X_TG.translation() = scenario_.target.p_TG_T_m;
  t.X_IG = t.X_IT * X_TG;
  t.v_G_I = t.v_T_I + t.w_T_I.cross(R * scenario_.target.p_TG_T_m);
  return t;
}

const ContactTrace* Plant::trace(std::uint32_t episode_id) const {
  if (episode_id == 0) return nullptr;
  const ContactTrace& tr = traces_[(episode_id - 1) % traces_.size()];
  return tr.episode_id == episode_id ? &tr : nullptr;
}

const ContactSample& Plant::contact() {
  if (!latched_) {
    const double f = contact_.force_n;
    evaluateContact();
    contact_.force_n = f;  // the force applied over the last sub-step
  }
  return contact_;
}


}  // namespace grapple::plant

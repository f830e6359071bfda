// btMultiBody from our Model, and the base-point (ours) <-> base-CoM (Bullet) conversions.
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <Eigen/Eigenvalues>
#include <grapple/bullet/convert.hpp>
#include <grapple/bullet/multibody.hpp>
#include <stdexcept>

namespace grapple::bullet {
namespace {

using model::Model;
using model::State;


// Principal moments in the Bullet frame: diag(Q^T I Q).
btVector3 principalMoments(const model::Inertia& in, const Eigen::Matrix3d& Q) {
  const Eigen::Matrix3d D = Q.transpose() * in.I_c_kgm2 * Q;
  return btVector3(D(0, 0), D(1, 1), D(2, 2));
}

// Base CoM offset from the base frame origin, in I.
Eigen::Vector3d baseComOffset_I(const Model& m, const State& s) {
  return s.q_IB.normalized().toRotationMatrix() * m.body(0).inertia.c_m;
}

}  // namespace

Eigen::Matrix3d principalFrame(const model::Inertia& in) {
  const Eigen::Matrix3d& I = in.I_c_kgm2;
  if (I(0, 1) == 0.0 && I(0, 2) == 0.0 && I(1, 2) == 0.0 && I(1, 0) == 0.0 && I(2, 0) == 0.0 && I(2, 1) == 0.0)
    return Eigen::Matrix3d::Identity();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (I + I.transpose()));
  Eigen::Matrix3d Q = es.eigenvectors();
  if (Q.determinant() < 0.0) Q.col(2) = -Q.col(2);
  return Q;
}

std::unique_ptr<btMultiBody> buildMultiBody(const Model& m) {
  const int nl = m.nj();
  const model::Inertia& b0 = m.body(0).inertia;
  const Eigen::Matrix3d Q0 = principalFrame(b0);
  auto mb = std::make_unique<btMultiBody>(nl, b0.mass_kg, principalMoments(b0, Q0), /*fixedBase=*/false,
                                          /*canSleep=*/false);
  for (int i = 1; i <= nl; ++i) {
    const model::Body& b = m.body(i);
    const model::Body& p = m.body(b.parent);
    const Eigen::Matrix3d Qc = principalFrame(b.inertia), Qp = principalFrame(p.inertia);
    // parent-principal vectors -> this-principal vectors at theta 0 (Bullet's rotParentToThis)
    const Eigen::Matrix3d R_this_parent = Qc.transpose() * b.R_PJ.transpose() * Qp;
    const Eigen::Quaterniond q(R_this_parent);
    const Eigen::Vector3d parentComToPivot = Qp.transpose() * (b.p_PJ_P - p.inertia.c_m);
    const Eigen::Vector3d pivotToCom = Qc.transpose() * b.inertia.c_m;
    mb->setupRevolute(i - 1, b.inertia.mass_kg, principalMoments(b.inertia, Qc), b.parent - 1, btq(q),
                      bt(Qc.transpose() * b.axis_B), bt(parentComToPivot), bt(pivotToCom),
                      /*disableParentCollision=*/true);
  }
  mb->finalizeMultiDof();
  // Defaults that break conservation (platform-notes.md, Bullet).
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setMaxCoordinateVelocity(1e30);
  mb->setUseGyroTerm(true);
  mb->setCanSleep(false);
  mb->setHasSelfCollision(false);
  setMultiBodyState(*mb, m, m.zeroState());
  return mb;
}

void configureWorldForOrbit(btMultiBodyDynamicsWorld& world) { world.setGravity(btVector3(0, 0, 0)); }

OrbitWorld::OrbitWorld()
    : config(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher(std::make_unique<btCollisionDispatcher>(config.get())),
      broadphase(std::make_unique<btDbvtBroadphase>()),
      solver(std::make_unique<btMultiBodyConstraintSolver>()),
      world(std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(), config.get())) {
  configureWorldForOrbit(*world);
}

OrbitWorld::~OrbitWorld() {
  world.reset();  // before the parts it points to
  solver.reset();
  broadphase.reset();
  dispatcher.reset();
  config.reset();
}

void setMultiBodyState(btMultiBody& mb, const Model& m, const State& s) {
  m.checkState(s);
  if (mb.getNumLinks() != m.nj()) throw model::ModelError("setMultiBodyState: multibody does not match the model");
  const Eigen::Quaterniond q_IB = s.q_IB.normalized();
  const Eigen::Matrix3d Q0 = principalFrame(m.body(0).inertia);
  const Eigen::Vector3d r = baseComOffset_I(m, s);
  const Eigen::Quaterniond q_IP(q_IB.toRotationMatrix() * Q0);
  mb.setBasePos(bt(s.p_B_I + r));
  mb.setWorldToBaseRot(btq(q_IP.conjugate()));
  mb.setBaseVel(bt(s.v_B_I + s.w_B_I.cross(r)));
  mb.setBaseOmega(bt(s.w_B_I));
  for (int k = 0; k < m.nj(); ++k) {
    mb.setJointPos(k, s.theta_rad[k]);
    mb.setJointVel(k, s.theta_dot_rad_s[k]);
  }
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  mb.forwardKinematics(world_to_local, local_origin);
}

void getMultiBodyState(const btMultiBody& mb, const Model& m, State& s) {
  if (mb.getNumLinks() != m.nj()) throw model::ModelError("getMultiBodyState: multibody does not match the model");
  s.theta_rad.resize(m.nj());
  s.theta_dot_rad_s.resize(m.nj());
  const Eigen::Matrix3d Q0 = principalFrame(m.body(0).inertia);
  const Eigen::Quaterniond q_IP = eigq(mb.getWorldToBaseRot()).conjugate().normalized();
  s.q_IB = Eigen::Quaterniond(q_IP.toRotationMatrix() * Q0.transpose()).normalized();
  const Eigen::Vector3d r = s.q_IB.toRotationMatrix() * m.body(0).inertia.c_m;
  s.w_B_I = eig(mb.getBaseOmega());
  s.p_B_I = eig(mb.getBasePos()) - r;
  s.v_B_I = eig(mb.getBaseVel()) - s.w_B_I.cross(r);
  for (int k = 0; k < m.nj(); ++k) {
    s.theta_rad[k] = mb.getJointPos(k);
    s.theta_dot_rad_s[k] = mb.getJointVel(k);
  }
}

Eigen::Isometry3d bodyPose(const btMultiBody& mb, const Model& m, int body) {
  const model::Inertia& in = m.body(body).inertia;
  const Eigen::Matrix3d Q = principalFrame(in);
  Eigen::Matrix3d R_IP;
  Eigen::Vector3d c;
  if (body == 0) {
    R_IP = eigq(mb.getWorldToBaseRot()).conjugate().normalized().toRotationMatrix();
    c = eig(mb.getBasePos());
  } else {
    const btTransform& X = mb.getLink(body - 1).m_cachedWorldTransform;
    R_IP = eigm(X.getBasis());
    c = eig(X.getOrigin());
  }
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = R_IP * Q.transpose();
  out.translation() = c - out.linear() * in.c_m;
  return out;
}

void addGeneralizedForces(btMultiBody& mb, const Model& m, const State& s,
                          const Eigen::Ref<const Eigen::VectorXd>& tau) {
  if (tau.size() != m.nv()) throw model::ModelError("addGeneralizedForces: tau has the wrong size");
  const Eigen::Vector3d f = tau.head<3>();
  const Eigen::Vector3d n_B = tau.segment<3>(3);
  const Eigen::Vector3d r = baseComOffset_I(m, s);
  mb.addBaseForce(bt(f));
  mb.addBaseTorque(bt(n_B - r.cross(f)));  // torque about the CoM
  for (int k = 0; k < m.nj(); ++k) mb.addJointTorque(k, tau[6 + k]);
}

void accelerationsFromBullet(const Model& m, const State& s, const Eigen::Ref<const Eigen::VectorXd>& acc,
                             Eigen::Ref<Eigen::VectorXd> phi_ddot) {
  const Eigen::Vector3d wdot = acc.head<3>();
  const Eigen::Vector3d a_c = acc.segment<3>(3);
  const Eigen::Vector3d r = baseComOffset_I(m, s);
  // v_B = v_c - w x r, r rotating with the base: v_B_dot = a_c - w_dot x r - w x (w x r)
  phi_ddot.head<3>() = a_c - wdot.cross(r) - s.w_B_I.cross(s.w_B_I.cross(r));
  phi_ddot.segment<3>(3) = wdot;
  phi_ddot.tail(m.nj()) = acc.tail(m.nj());
}

void bulletForwardDynamics(btMultiBody& mb, const Model& m, const State& s,
                           const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::Ref<Eigen::VectorXd> phi_ddot) {
  setMultiBodyState(mb, m, s);
  mb.clearForcesAndTorques();
  addGeneralizedForces(mb, m, s, tau);
  const int n = 6 + mb.getNumDofs();
  Eigen::VectorXd before(n), after(n);
  for (int k = 0; k < n; ++k) before[k] = mb.getVelocityVector()[k];
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;
  // qd += a dt inside; dt = 1 makes the velocity change the acceleration, to rounding.
  mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(1.0, scratch_r, scratch_v, scratch_m, false, false, false);
  for (int k = 0; k < n; ++k) after[k] = mb.getVelocityVector()[k];
  accelerationsFromBullet(m, s, after - before, phi_ddot);
  mb.clearForcesAndTorques();
  setMultiBodyState(mb, m, s);
}

}  // namespace grapple::bullet

// grapple::bullet: a free-floating btMultiBody built from our model::Model, and every conversion
// between our State convention and Bullet's, in one place.
//
// Bullet's frames: the base and each link frame sit at the body's CoM with axes along the body's
// principal axes of inertia (btMultiBody takes diagonal inertias). When a body's inertia is
// diagonal in its link frame the Bullet frame is the link frame translated to the CoM.
// Bullet's base velocity is the base CoM's, its base torque is about the base CoM; ours are the
// base link frame origin's (model.hpp). Link index in Bullet = body index - 1.
// Bullet's generalized velocity order is [w_base; v_base_com; qdot] (all in the world frame).
//
// Needs BT_USE_DOUBLE_PRECISION (carried by the Grapple::Bullet target).
#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <grapple/model/model.hpp>
#include <memory>

class btMultiBodyDynamicsWorld;
class btDefaultCollisionConfiguration;
class btCollisionDispatcher;
class btBroadphaseInterface;
class btMultiBodyConstraintSolver;

namespace grapple::bullet {

static_assert(sizeof(btScalar) == sizeof(double), "grapple needs Bullet in double precision");

// Rotation from the Bullet (principal) frame of a body to its link frame: columns are the
// principal axes; identity when the inertia is already diagonal. Right-handed.
Eigen::Matrix3d principalFrame(const model::Inertia& inertia);

// A floating-base multibody with the model's masses, inertias and joints, and the settings that
// keep momentum conserved: linear/angular damping 0, max coordinate velocity 1e30, gyroscopic
// term on, no sleeping, no self collision. Gravity is a world setting: see configureWorldForOrbit.
// The state is the model's zero state. No colliders are attached (the plant adds them) and the
// model's joint limits are not enforced (no btMultiBodyJointLimitConstraint is added).
std::unique_ptr<btMultiBody> buildMultiBody(const model::Model& model);

// Zero gravity (orbit). The plant calls this on the world it builds.
void configureWorldForOrbit(btMultiBodyDynamicsWorld& world);

// A multibody world with everything it needs, zero gravity. Members are built in order and the
// world is destroyed first. Multibodies added to it stay owned by the caller: remove them
// (world->removeMultiBody) before they are destroyed.
struct OrbitWorld {
  OrbitWorld();
  ~OrbitWorld();
  OrbitWorld(const OrbitWorld&) = delete;
  OrbitWorld& operator=(const OrbitWorld&) = delete;
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
};

// Writes base pose/twist (converted from the base frame origin to the base CoM) and joints.
// Also refreshes Bullet's cached link transforms (forwardKinematics), so link poses are valid.
// (That refresh allocates small Bullet arrays; getMultiBodyState does not allocate when the
// state already has the model's sizes.)
void setMultiBodyState(btMultiBody& mb, const model::Model& model, const model::State& state);
// Reads them back into our convention. state must have the model's sizes (resized if not).
void getMultiBodyState(const btMultiBody& mb, const model::Model& model, model::State& state);

// Pose of our body frame (link frame) and our body CoM from Bullet's cached transforms.
Eigen::Isometry3d bodyPose(const btMultiBody& mb, const model::Model& model, int body);

// Adds our generalized forces tau = [f_base (I); torque about the base frame origin (I); joint
// torques] to the multibody (base force at the CoM, torque shifted to the CoM). Needs the state
// that is set (for the base CoM offset).
void addGeneralizedForces(btMultiBody& mb, const model::Model& model, const model::State& state,
                          const Eigen::Ref<const Eigen::VectorXd>& tau);

// Converts Bullet's acceleration vector [w_dot (world); classical CoM acceleration (world);
// qdd] to our phi_ddot = [v_B_dot; w_B_dot; theta_ddot] for the given state.
void accelerationsFromBullet(const model::Model& model, const model::State& state,
                             const Eigen::Ref<const Eigen::VectorXd>& bullet_acc,
                             Eigen::Ref<Eigen::VectorXd> phi_ddot);

// Bullet's forward dynamics (articulated-body algorithm) for state and tau, in our convention.
// Sets the state, clears forces, applies tau, runs
// computeAccelerationsArticulatedBodyAlgorithmMultiDof and recovers the acceleration from the
// velocity change; the multibody is left in `state` with forces cleared. Allocates Bullet
// scratch arrays: meant for checks and tests, not for a step loop.
void bulletForwardDynamics(btMultiBody& mb, const model::Model& model, const model::State& state,
                           const Eigen::Ref<const Eigen::VectorXd>& tau,
                           Eigen::Ref<Eigen::VectorXd> phi_ddot);

}  // namespace grapple::bullet

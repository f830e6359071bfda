// grapple::model: the free-floating robot as an immutable Model (built once, by loadUrdf or
// ModelBuilder) and a Data workspace allocated once from it (Pinocchio Model/Data, style.md 1-2).
//
// Conventions (docs/model.md has the long form):
// * I is the inertial frame. Body 0 is the floating base (the URDF root link); bodies 1..nj each
//   carry one revolute joint (joint k moves body k+1). Fixed joints are merged: a fixed child
//   link becomes part of its parent body (mass lumped, frame remembered for point()).
// * Each body's frame is its URDF link frame; a joint's frame is its child link's frame, so the
//   joint axis and joint origin are those of the URDF <joint>. Inertia is about the CoM, in link
//   axes (URDF <inertial>).
// * The base point is the base LINK FRAME ORIGIN (not necessarily the base CoM): p_B_I, v_B_I.
// * Generalized velocity phi_dot = [v_B_I; w_B_I; theta_dot] (capture.md §1), nv = 6 + nj, all
//   base components in I. Conjugate generalized force: [force on the base (N, in I); torque on
//   the base about the base point (N m, in I); joint torques].
// * Joint order: bodies depth-first from the root, a parent before its children; siblings in
//   urdfdom's order (by joint name). For a serial chain this is the chain order.
// * Jacobians are 6 x nv with rows [linear velocity of the point (0-2); angular velocity (3-5)],
//   in I; the six base columns included (the base is free).
// * No gravity anywhere (orbit). Quaternions scalar first (Eigen's constructor order w,x,y,z).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace grapple::model {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Bad user input (URDF, names, sizes): the message names the file, link/joint and value.
class ModelError : public std::runtime_error {
 public:
  explicit ModelError(const std::string& what) : std::runtime_error(what) {}
};

// Floating-base state.
struct State {
  Eigen::Vector3d p_B_I = Eigen::Vector3d::Zero();  // base link frame origin in I [m]
  Eigen::Quaterniond q_IB = Eigen::Quaterniond::Identity();  // base attitude, B -> I
  Eigen::Vector3d v_B_I = Eigen::Vector3d::Zero();  // velocity of the base frame origin, in I [m/s]
  Eigen::Vector3d w_B_I = Eigen::Vector3d::Zero();  // base angular velocity, in I [rad/s]
  Eigen::VectorXd theta_rad, theta_dot_rad_s;       // joints [rad], [rad/s]
};

// A point (and a frame orientation) fixed on a body. R_BF is the orientation of the named
// frame relative to the body frame (identity unless the frame is a merged fixed link).
struct PointRef {
  int body = 0;
  Eigen::Vector3d p_body_m = Eigen::Vector3d::Zero();  // point in body frame [m]
  Eigen::Matrix3d R_BF = Eigen::Matrix3d::Identity();  // frame F -> body frame
};

// Mass properties of one link: mass, CoM in the link frame, rotational inertia about the CoM in
// link-frame axes.
struct Inertia {
  double mass_kg = 0.0;
  Eigen::Vector3d c_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_c_kgm2 = Eigen::Matrix3d::Zero();
};

// A collision sphere fixed on a body (from URDF <collision><sphere>); the plant uses these.
struct CollisionSphere {
  std::string link;  // URDF link that declared it
  int body = 0;
  Eigen::Vector3d p_body_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

// One body after fixed-link merging (read-only view of the model constants).
struct Body {
  std::string name;  // URDF link name of the moving link
  int parent = -1;   // parent body, -1 for the base
  std::string joint_name;  // joint that moves this body ("" for the base)
  Eigen::Matrix3d R_PJ = Eigen::Matrix3d::Identity();  // joint frame (= body frame at theta 0) -> parent body frame
  Eigen::Vector3d p_PJ_P = Eigen::Vector3d::Zero();    // joint origin in the parent body frame [m]
  Eigen::Vector3d axis_B = Eigen::Vector3d::UnitZ();   // unit joint axis in the body frame
  Inertia inertia;  // merged mass properties of the body (link frame)
};

class ModelBuilder;

// Robot constants; immutable once built (Drake's build-then-freeze).
class Model {
 public:
  int nj() const { return static_cast<int>(bodies_.size()) - 1; }
  int nv() const { return 6 + nj(); }
  int bodyCount() const { return static_cast<int>(bodies_.size()); }
  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }  // URDF path or "builder"
  const std::vector<Body>& bodies() const { return bodies_; }
  const Body& body(int i) const { return bodies_.at(static_cast<std::size_t>(i)); }
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  const Eigen::VectorXd& jointLowerLimits_rad() const { return lower_; }
  const Eigen::VectorXd& jointUpperLimits_rad() const { return upper_; }
  const Eigen::VectorXd& jointEffortLimits_Nm() const { return effort_; }  // inf if none/zero
  int jointIndex(const std::string& joint_name) const;  // throws ModelError naming the joint
  // Body of a link; merged fixed links resolve to the body they were merged into.
  int bodyIndex(const std::string& link_name) const;  // throws ModelError naming the link
  bool hasLink(const std::string& link_name) const;
  // Point at offset_m (in the named link's frame) on that link; merged fixed links: the offset
  // is re-expressed in the body frame and R_BF is the link's orientation in the body.
  PointRef point(const std::string& link_name,
                 const Eigen::Vector3d& offset_m = Eigen::Vector3d::Zero()) const;
  double totalMass_kg() const { return total_mass_; }
  const std::vector<CollisionSphere>& collisionSpheres() const { return spheres_; }
  // A State of the right sizes: base at the origin, identity attitude, joints zero, at rest.
  State zeroState() const;
  // Throws ModelError if the state has wrong sizes or non-finite values.
  void checkState(const State& s) const;

 private:
  friend class ModelBuilder;
  struct Frame {
    std::string link;
    int body;
    Eigen::Matrix3d R_BL;
    Eigen::Vector3d p_BL_B;
  };
  std::string name_, source_;
  std::vector<Body> bodies_;
  std::vector<Frame> frames_;  // every URDF link (moving and merged)
  std::vector<std::string> joint_names_;
  Eigen::VectorXd lower_, upper_, effort_;
  std::vector<CollisionSphere> spheres_;
  double total_mass_ = 0.0;
};

// Programmatic build. Validates every input (throws ModelError naming link/joint and value);
// finalize() merges nothing further and freezes. Tests use tiny inline models.
class ModelBuilder {
 public:
  explicit ModelBuilder(std::string model_name = "model", std::string source = "builder");
  // The floating base; must be the first call. Returns body index 0.
  int setBase(const std::string& link_name, const Inertia& inertia);
  // A revolute joint on parent_link (any link added so far, moving or merged). X_PJ: joint
  // origin (pose of the child link frame at theta 0) in parent_link's frame. Returns the body.
  int addRevolute(const std::string& joint_name, const std::string& parent_link,
                  const Eigen::Isometry3d& X_PJ, const Eigen::Vector3d& axis,
                  const std::string& child_link, const Inertia& inertia,
                  double lower_rad = -std::numeric_limits<double>::infinity(),
                  double upper_rad = std::numeric_limits<double>::infinity(),
                  double effort_Nm = std::numeric_limits<double>::infinity());
  // A link rigidly attached to parent_link (merged into its body). inertia.mass_kg == 0 means
  // a massless frame (e.g. the end-effector).
  void addFixed(const std::string& joint_name, const std::string& parent_link,
                const Eigen::Isometry3d& X_PL, const std::string& child_link,
                const Inertia& inertia = Inertia{});
  void addCollisionSphere(const std::string& link_name, const Eigen::Vector3d& center_link_m,
                          double radius_m);
  Model finalize();

 private:
  Model m_;
  bool has_base_ = false, finalized_ = false;
  std::vector<std::string> joint_names_all_;
  std::vector<double> lower_, upper_, effort_;
  void requireOpen(const char* what) const;
  void checkNewLink(const std::string& link) const;
  const Model::Frame& frameOf(const std::string& link, const std::string& ctx) const;
};

// Root link = floating base; revolute, continuous and fixed joints (fixed links merged).
// Throws ModelError (naming the file and the link/joint/value) for: missing file, malformed XML,
// not a tree, unsupported joint type, negative/zero mass, non-positive-definite inertia (or one
// violating the triangle inequality), zero axis, a moving link with no mass.
// Joint limits from <limit> (continuous: +-inf); effort 0 or missing: inf.
Model loadUrdf(const std::string& path);

// Workspace for every algorithm; all buffers allocated here, none in the algorithms.
// Spatial quantities are 6-vectors [linear; angular] in I axes about the current base point p_B
// (a moving origin: numerically better than I's origin, and the base twist is [v_B; w_B]).
struct Data {
  explicit Data(const Model& model);

  // forwardKinematics
  std::vector<Eigen::Matrix3d> R_I;   // body -> I
  std::vector<Eigen::Vector3d> p_I;   // body frame origin in I [m]
  std::vector<Eigen::Vector3d> c_I;   // body CoM in I [m]
  std::vector<Vector6d> V;            // body twist about p_B, in I
  std::vector<Vector6d> S;            // joint motion subspace about p_B, in I (S[0] unused)
  // crba, nonlinearEffects, rnea, computeDynamics
  std::vector<Matrix6d> M;            // body spatial inertia about p_B, in I
  std::vector<Matrix6d> Ic;           // composite inertia about p_B, in I
  Eigen::MatrixXd H;                  // generalized inertia nv x nv (eq. 1)
  // nonlinearEffects / rnea
  std::vector<Vector6d> a;            // body spatial accelerations
  std::vector<Vector6d> f;            // body spatial forces
  Eigen::VectorXd C;                  // Coriolis/centrifugal nv (eq. 1, no gravity)
  Eigen::VectorXd tau;                // rnea output nv
  // forwardDynamics
  Eigen::VectorXd phi_ddot;           // nv
  Eigen::LLT<Eigen::MatrixXd> llt;    // Cholesky of H
  // Jacobians and derived quantities
  Eigen::MatrixXd J;                  // 6 x nv point Jacobian (generalizedJacobian, effectiveMass, IK)
  Eigen::Matrix<double, 6, Eigen::Dynamic> X;  // 6 x nj: H_b^-1 H_bm
  Eigen::VectorXd w_nv, x_nv;         // nv workspaces
  Eigen::VectorXd dtheta;             // nj workspace (IK)
  Eigen::Vector3d com_I = Eigen::Vector3d::Zero();
};

// Body poses R_I, p_I, c_I, motion subspaces S and twists V from the state (M is filled by the
// dynamics algorithms).
void forwardKinematics(const Model& model, Data& data, const State& state);

// Pose (orientation R_BF of the point's frame, position of the point) in I. Needs forwardKinematics.
Eigen::Isometry3d pointPose(const Model& model, const Data& data, const PointRef& point);
// Twist [linear velocity of the point; angular velocity] in I. Needs forwardKinematics.
Vector6d pointVelocity(const Model& model, const Data& data, const PointRef& point);
// J (6 x nv): pointVelocity = J phi_dot. Needs forwardKinematics.
void pointJacobian(const Model& model, const Data& data, const PointRef& point,
                   Eigen::Ref<Eigen::MatrixXd> J_6xnv);
// J_dot phi_dot: classical acceleration of the point (and angular acceleration) when
// phi_ddot = 0. Runs forwardKinematics; fills data.a.
Vector6d pointJacobianDotTimesV(const Model& model, Data& data, const State& state,
                                const PointRef& point);

// data.H (eq. 1), data.M and data.Ic. Runs forwardKinematics.
void crba(const Model& model, Data& data, const State& state);
// One kinematics pass for both: data.H (as crba) and data.C (as nonlinearEffects).
void computeDynamics(const Model& model, Data& data, const State& state);
// data.C: Coriolis/centrifugal generalized forces (eq. 1), no gravity. Runs forwardKinematics.
void nonlinearEffects(const Model& model, Data& data, const State& state);
// data.tau = H phi_ddot + C (inverse dynamics). Runs forwardKinematics; returns data.tau.
const Eigen::VectorXd& rnea(const Model& model, Data& data, const State& state,
                            const Eigen::Ref<const Eigen::VectorXd>& phi_ddot);
// data.phi_ddot = H^-1 (tau - C) via Cholesky (data.llt). Runs computeDynamics.
// Returns false (phi_ddot untouched) if H is not positive definite.
bool forwardDynamics(const Model& model, Data& data, const State& state,
                     const Eigen::Ref<const Eigen::VectorXd>& tau);

// System centre of mass in I (also stored in data.com_I). Runs forwardKinematics.
Eigen::Vector3d centerOfMass(const Model& model, Data& data, const State& state);
struct Momentum {
  Eigen::Vector3d P_I = Eigen::Vector3d::Zero();  // linear momentum [kg m/s]
  Eigen::Vector3d L_I = Eigen::Vector3d::Zero();  // angular momentum about the system CoM [kg m^2/s]
};
// Summed body by body (sum m v_c, sum I w + (c - com) x m v_c). Runs forwardKinematics.
Momentum momentum(const Model& model, Data& data, const State& state);

// Generalized Jacobian (eq. 29): x_e_dot = J_f theta_dot + drift, with the base moving as
// momentum conservation requires. drift = J_b H_b^-1 h_b, h_b the system momentum [P; L about
// p_B] of the state (zero when the momentum is zero). Runs crba; fills data.J and data.X.
void generalizedJacobian(const Model& model, Data& data, const State& state, const PointRef& point,
                         Eigen::Ref<Eigen::MatrixXd> J_f_6xnj,
                         Eigen::Ref<Vector6d> drift);
// The same from data already filled by crba or computeDynamics for this state (no kinematics
// pass; the caller guarantees data matches state).
void generalizedJacobianFromDynamics(const Model& model, Data& data, const State& state,
                                     const PointRef& point, Eigen::Ref<Eigen::MatrixXd> J_f_6xnj,
                                     Eigen::Ref<Vector6d> drift);
// Base twist [v_B; w_B] for the state's base pose, theta, theta_dot and the given momentum
// (P_I, L_I about the system CoM). The state's base velocity is ignored. Runs crba.
Vector6d baseTwistFromMomentum(const Model& model, Data& data, const State& state,
                               const Momentum& h);

// H_b^-1 for the floating base's 6x6 block of H by its structure (closed form, one 3x3
// inverse): H_b = [[m E, -m [c]x], [m [c]x, I_C - m [c]x [c]x]] (c: CoM from p_B, I_C: about
// the CoM), so w = I_C^-1 (n - c x f), v = f / m + c x w. Cheaper than a 6x6 Cholesky per
// right-hand side. [no alloc]
class BaseInertiaSolver {
 public:
  explicit BaseInertiaSolver(const Eigen::Ref<const Matrix6d>& Hb) {
    m_ = Hb(0, 0);
    const Eigen::Matrix3d cx = -Hb.block<3, 3>(0, 3) / m_;
    c_ = Eigen::Vector3d(cx(2, 1), cx(0, 2), cx(1, 0));
    const Eigen::Matrix3d I_C = Hb.block<3, 3>(3, 3) + m_ * cx * cx;
    I_C_inv_ = I_C.inverse();  // 3x3: closed form
  }
  Vector6d solve(const Eigen::Ref<const Vector6d>& y) const {
    Vector6d x;
    x.tail<3>() = I_C_inv_ * (y.tail<3>() - c_.cross(y.head<3>()));
    x.head<3>() = y.head<3>() / m_ + c_.cross(x.tail<3>());
    return x;
  }

 private:
  double m_ = 1.0;
  Eigen::Vector3d c_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_C_inv_ = Eigen::Matrix3d::Identity();
};

// How the base answers the joints: base twist = b0 - Xm theta_dot.
// kFree: the system momentum h is conserved (eq. 29): Xm = H_b^-1 H_bm, b0 = H_b^-1 h_b, h_b
// the momentum about p_B. kAttitudeHeld (ours, capture.base hold_attitude): the base's
// attitude actuators hold w_B = 0 (angular momentum not conserved), its translation is free:
// P = M v_B + H_vm theta_dot, so Xm = [H_vm / M; 0], b0 = [P / M; 0].
enum class BaseMotion : std::uint8_t { kFree, kAttitudeHeld };

// The momentum about the base point p_B, [P; L_c + (com - p_B) x P], from data filled by crba.
Vector6d momentumAboutBase(const Model& model, const Data& data, const State& state, const Momentum& h);

// The generalized Jacobian of the point under a base motion (eq. 29 for kFree): from data
// filled by crba for the state and the solver of its H_b, fills data.J, data.X = H_b^-1 H_bm,
// the motion map Xm and b0 (above), J_f = J_m - J_b Xm and drift = J_b b0 (x_e_dot = J_f
// theta_dot + drift). The capture planner's per-step call. [no alloc]
void generalizedJacobianFromMomentum(const Model& model, Data& data, const State& state, const PointRef& point,
                                     const Momentum& h, BaseMotion motion, const BaseInertiaSolver& hb_solver,
                                     Eigen::Matrix<double, 6, Eigen::Dynamic>& Xm, Vector6d& b0,
                                     Eigen::MatrixXd& J_f, Vector6d& drift);

// The base twist b0 - Xm qd, evaluated directly from data filled by crba for the state:
// H_b^-1 (h_b - H_bm qd) (kFree) or [(P - H_vm qd) / M; 0] (kAttitudeHeld). [no alloc]
Vector6d baseTwistFromMomentumFromDynamics(const Model& model, const Data& data, const State& state,
                                           const Momentum& h, BaseMotion motion, const Eigen::VectorXd& qd);

// Effective mass of the point along unit u_I, base free (eq. 4):
// m_e = 1 / (u^T J_v H^-1 J_v^T u). Runs crba and factorizes H (data.llt).
// Returns NaN if H is not positive definite.
double effectiveMass(const Model& model, Data& data, const State& state, const PointRef& point,
                     const Eigen::Vector3d& u_I);
// The same from data.H (and kinematics) already filled by crba or computeDynamics for the state.
double effectiveMassFromDynamics(const Model& model, Data& data, const PointRef& point,
                                 const Eigen::Vector3d& u_I);
// Integrated effective mass (eq. 14); m_t target mass, I_t_I its inertia about its CoM in I,
// r_tp_I contact point from the target CoM, u_n_I unit contact normal.
double integratedEffectiveMass(double m_e, double m_t, const Eigen::Matrix3d& I_t_I,
                               const Eigen::Vector3d& r_tp_I, const Eigen::Vector3d& u_n_I);

// Inverse kinematics with the base pose held (damped least squares on the joint columns;
// joint limits enforced by clamping after each step).
struct IkOptions {
  int max_iterations = 200;
  double tolerance_m = 1e-8;     // position error norm
  double tolerance_rad = 1e-8;   // orientation error norm (pose IK)
  double damping = 1e-3;         // lambda of (J J^T + lambda^2 E)
  double max_step_rad = 0.2;     // per-iteration cap on |dtheta|_inf
};
struct IkResult {
  bool converged = false;
  double error = 0.0;  // final error norm (position [m], or position + orientation for pose)
  int iterations = 0;
};
// state.theta_rad is the initial guess and receives the solution (base pose untouched).
IkResult inverseKinematicsPosition(const Model& model, Data& data, State& state,
                                   const PointRef& point, const Eigen::Vector3d& p_target_I,
                                   const IkOptions& options = IkOptions{});
IkResult inverseKinematicsPose(const Model& model, Data& data, State& state,
                               const PointRef& point, const Eigen::Isometry3d& X_target_I,
                               const IkOptions& options = IkOptions{});

}  // namespace grapple::model

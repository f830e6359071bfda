// grapple::plant: the Bullet world of the mission (mission.md "Participants", capture.md §3):
// the robot as a floating-base btMultiBody (grapple_bullet, same URDF as the model), the target
// as a free btRigidBody, our compliant contact law between the end-effector tip sphere and the
// target shape, and the latch. No DDS here: the grapple-plant participant wires it to the bus.
// docs/plant.md has the long form (time stepping, contact sub-steps, what each measurement is).
//
// Stepping: step(duration) advances by whole internal steps of options.dt_s (scenario sim.dt_s).
// An internal step runs as one Bullet step, or, while in contact or about to be (gap below
// lookahead x closing speed x dt), as ceil(dt / substep) equal Bullet sub-steps at which the
// contact law is evaluated and applied (contact.substep_s).
//
// Thread-compatible; not copyable. Allocation happens in the constructor only (and the first
// time an episode or a capture is recorded; the episodes' sub-step traces are preallocated).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "grapple/contact/contact_law.hpp"
#include "grapple/model/model.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::plant {

// Bad input to the plant (a command with NaN, a wrong joint count, a bad override).
class PlantError : public std::runtime_error {
 public:
  explicit PlantError(const std::string& what) : std::runtime_error(what) {}
};

struct PlantOptions {
  double dt_s = 0.0;         // internal step; 0: scenario sim.dt_s
  double substep_s = 0.0;    // contact sub-step; 0: scenario contact.substep_s
  std::optional<bool> latch; // unset: scenario contact.latch
  double lookahead = 3.0;    // sub-step when gap < lookahead * closing speed * dt (+ margin)
  double gap_margin_m = 1e-6;
  // Lower bound on v0 in lambda = f K / v0 (eq. 22): a grazing touch would make lambda blow up.
  double min_onset_velocity_m_s = 1e-3;
  // Bullet's integrators are first order: momentum and the centre-of-mass path drift by O(dt)
  // (1e-3 relative measured at 1 kHz). With this on, after every Bullet step the plant adds the
  // rigid-body velocity (and translation) to each free system (robot, target; or both once
  // latched) that restores the momentum and CoM path implied by the external impulses applied
  // (actuation and contact, bookkept independently of Bullet). docs/plant.md; the corrections
  // are reported (maxCorrection) and are O(dt^2) per step.
  bool conserve_momentum = true;
  // Contact traces (ContactTrace): sub-steps kept per episode, and how many episodes' traces
  // are kept (a ring: episode i's trace is reused when episode i + trace_slots begins). All
  // allocated in the constructor.
  std::size_t trace_capacity = 20000;
  int trace_slots = 4;
};

// Largest per-Bullet-step correction applied by the momentum projection (absolute).
struct Corrections {
  double linear_N_s = 0.0;
  double angular_N_m_s = 0.0;
  double com_m = 0.0;
};

// What the actuators apply (held until the next setActuation).
struct Actuation {
  Eigen::Vector3d base_force_I_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d base_torque_I_Nm = Eigen::Vector3d::Zero();  // about the base frame origin
  Eigen::VectorXd joint_torque_Nm;                              // model joint order
};

// "" if the actuation can be applied to a robot with nj joints, else the reason, naming the
// field, the index and the value (NaN/Inf anywhere, wrong joint count).
std::string checkActuation(const Actuation& a, int nj);

// Contact geometry and law of the current (last evaluated) instant.
struct ContactSample {
  bool evaluated = false;       // geometry computed at least once
  double gap_m = 0.0;           // signed distance tip sphere <-> target shape (< 0: penetration)
  double penetration_m = 0.0;   // d = max(0, -gap)
  double rate_m_s = 0.0;        // d_dot, > 0 while compressing
  double force_n = 0.0;         // normal force of eq. 15 now (0 out of contact)
  Eigen::Vector3d normal_I = Eigen::Vector3d::UnitX();  // unit, from the target into the tip
  Eigen::Vector3d point_I = Eigen::Vector3d::Zero();    // on the target surface
};

// One contact episode, first touch to separation (or to the latch).
struct ContactEpisode {
  std::uint32_t id = 0;             // from 1
  bool active = false;
  double start_time_s = 0.0;
  double end_time_s = 0.0;          // valid when !active
  double onset_velocity_m_s = 0.0;  // v0: d_dot at the first sub-step with d > 0 (eq. 22)
  double lambda = 0.0;              // damping of eq. 22 used for the episode
  double peak_force_n = 0.0;
  double peak_time_s = 0.0;
  double impulse_n_s = 0.0;         // sum of F h over the sub-steps
  double max_penetration_m = 0.0;
  double duration_s = 0.0;          // time with d > 0 so far
  double exit_rate_m_s = 0.0;       // d_dot at separation (< 0)
  bool ended_by_latch = false;
};

// The sub-step history of one episode: one sample per contact sub-step at which the law was
// applied (the sub-steps summed in impulse_n_s and counted in duration_s; not the sub-step that
// found the separation or closed the latch, which applies no force). So max(force_n) is the
// episode's peak_force_n and the sum of force_n[i] * h, in order, its impulse_n_s exactly.
struct ContactTrace {
  std::uint32_t episode_id = 0;       // the episode recorded (0: none yet)
  std::uint64_t substeps = 0;         // sub-steps of the episode, kept or not
  std::vector<double> t_s;            // sim time at the start of the sub-step [s]
  std::vector<double> penetration_m;  // d
  std::vector<double> rate_m_s;       // d_dot (> 0 compressing)
  std::vector<double> force_n;        // eq. 15 force applied over the sub-step [N]
  // More sub-steps than PlantOptions::trace_capacity: the first ones are kept.
  bool truncated() const { return substeps > t_s.size(); }
};

// Target measurements (true target).
struct TargetMeasurement {
  Eigen::Isometry3d X_IT = Eigen::Isometry3d::Identity();  // target frame at its CoM
  Eigen::Vector3d v_T_I = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_T_I = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_IG = Eigen::Isometry3d::Identity();  // grasp frame
  Eigen::Vector3d v_G_I = Eigen::Vector3d::Zero();
  // I_t w_dot + w x I_t w in T (true inertia); w_dot by differencing the body rates w_T_T over
  // the last internal step, w at its midpoint. Zero before the first step.
  Eigen::Vector3d euler_torque_T_Nm = Eigen::Vector3d::Zero();
};

// Robot measurements, our conventions (model.hpp).
struct RobotMeasurement {
  model::State state;
  Eigen::VectorXd tau_applied_Nm;          // joint torques applied over the last step
  std::vector<std::uint8_t> at_limit;      // 1: joint within 1e-4 rad of a finite limit
  Eigen::Isometry3d X_IE = Eigen::Isometry3d::Identity();  // end-effector tip frame (model FK)
  model::Vector6d V_E = model::Vector6d::Zero();           // [v; w] of the tip, in I
  // The system is the robot alone, or robot + target once latched (they are one body then).
  Eigen::Vector3d com_I = Eigen::Vector3d::Zero();
  Eigen::Vector3d P_I = Eigen::Vector3d::Zero();  // linear momentum [N s]
  Eigen::Vector3d L_I = Eigen::Vector3d::Zero();  // angular momentum about com_I [N m s]
};

struct CaptureRecord {
  double time_s = 0.0;
  RobotMeasurement robot;     // at the latch instant
  TargetMeasurement target;
  Eigen::Isometry3d X_EG = Eigen::Isometry3d::Identity();  // grasp frame G in tip frame E
  // Capture impulse [f; n] on the tip body at the latch point (the target gets its opposite),
  // [N s; N m s] in I: the momentum exchange that makes the pair one rigid body. robot and
  // target above are the states just after it.
  model::Vector6d impulse_I = model::Vector6d::Zero();
};

class Plant {
 public:
  explicit Plant(const scenario::Scenario& scenario, const PlantOptions& options = {});
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  // Overrides of the scenario's initial state (before or between steps). Throw PlantError on
  // wrong sizes / non-finite values. Not allowed once latched.
  void setRobotState(const model::State& state);
  void setTargetState(const Eigen::Vector3d& p_T_I, const Eigen::Quaterniond& q_IT,
                      const Eigen::Vector3d& v_T_I, const Eigen::Vector3d& w_T_I);
  // Throws PlantError (message of checkActuation) and keeps the previous actuation if bad.
  void setActuation(const Actuation& actuation);
  void zeroActuation();

  // Advances by round(duration / dt) internal steps (at least 1). Returns false (and stops
  // advancing) on a numerical fault; fault() says what.
  bool step(double duration_s);
  const std::string& fault() const { return fault_; }

  double time_s() const { return time_s_; }
  std::uint64_t internalSteps() const { return internal_steps_; }
  std::uint64_t contactSubsteps() const { return contact_substeps_; }  // Bullet steps at substep size
  double dt_s() const { return dt_s_; }
  double substep_s() const { return substep_s_; }
  bool latchEnabled() const { return latch_enabled_; }
  bool latched() const { return latched_; }
  double tipRadius_m() const { return tip_radius_m_; }
  std::uint64_t jointLimitHits() const { return limit_hits_; }  // rising edges of at_limit
  const Corrections& maxCorrection() const { return max_corr_; }

  // Measurements of the current state (computed on call; cheap).
  const RobotMeasurement& robot();
  const TargetMeasurement& target();
  const ContactSample& contact();  // geometry refreshed for the current state
  const std::vector<ContactEpisode>& episodes() const { return episodes_; }
  // The trace of episode `episode_id` (complete once the episode is inactive); nullptr if there
  // is no such episode or its slot was reused (PlantOptions::trace_slots later episodes began).
  const ContactTrace* trace(std::uint32_t episode_id) const;
  const std::optional<CaptureRecord>& capture() const { return capture_; }

  const model::Model& model() const { return *model_; }
  const scenario::Scenario& scenario() const { return scenario_; }
  const contact::ContactLaw& law() const { return scenario_.contact.law; }

 private:
  struct Bt;  // Bullet objects
  void evaluateContact();
  void worldStep(double h, bool with_contact);
  void updateLimits();
  void closeLatch();
  void applyLatchImpulse(const Eigen::Vector3d& p_latch_I);
  // Invariants of one free system (robot, target, or both when latched).
  struct Invariants {
    double M = 0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();    // centre of mass
    Eigen::Vector3d P = Eigen::Vector3d::Zero();    // linear momentum
    Eigen::Vector3d L_O = Eigen::Vector3d::Zero();  // angular momentum about I's origin
    Eigen::Matrix3d I_c = Eigen::Matrix3d::Zero();  // rotational inertia about c (locked joints)
  };
  void robotInvariants(Invariants& out, bool with_target);
  void targetInvariants(Invariants& out) const;
  void resyncExpected();
  void project(double h);

  scenario::Scenario scenario_;
  std::shared_ptr<const model::Model> model_;
  PlantOptions options_;
  double dt_s_ = 0, substep_s_ = 0, tip_radius_m_ = 0;
  bool latch_enabled_ = true, latched_ = false;
  model::PointRef tip_;           // tip sphere centre (and the end-effector frame)
  model::PointRef ee_;            // the scenario's end-effector point
  std::unique_ptr<Bt> bt_;
  std::unique_ptr<model::Data> data_;
  model::State state_;            // robot state scratch (read from Bullet)
  Actuation act_;
  Eigen::VectorXd tau_gen_;       // [f; n; joint torques]
  RobotMeasurement robot_;
  TargetMeasurement target_;
  ContactSample contact_;
  std::vector<ContactEpisode> episodes_;
  std::vector<ContactTrace> traces_;  // PlantOptions::trace_slots, reserved in the constructor
  ContactTrace* trace_ = nullptr;     // the active episode's
  std::optional<CaptureRecord> capture_;
  model::Vector6d latch_impulse_I_ = model::Vector6d::Zero();
  Eigen::Vector3d w_T_T_prev_ = Eigen::Vector3d::Zero();
  double time_s_ = 0;
  std::uint64_t internal_steps_ = 0, contact_substeps_ = 0, limit_hits_ = 0;
  std::vector<std::uint8_t> at_limit_prev_;
  std::string fault_;
  // Expected invariants (momentum bookkeeping of the projection): robot (or the latched system)
  // and target; impulses of the current Bullet step.
  Invariants exp_r_, exp_t_, now_;
  Eigen::Vector3d imp_r_P_ = Eigen::Vector3d::Zero(), imp_r_L_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d imp_t_P_ = Eigen::Vector3d::Zero(), imp_t_L_ = Eigen::Vector3d::Zero();
  Corrections max_corr_;
};

}  // namespace grapple::plant

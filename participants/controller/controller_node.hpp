#pragma once
// grapple-controller as a library (style.md 3): the mission phase machine (no DDS: Controller),
// the message checks and conversions, and the run loop on the bus that main() calls.
// docs/controller.md describes the phases, the lockstep rules and the choices.
//
// Phases (mission.md "Phases"): INIT (no capture plan yet) -> APPROACH (joint-space computed
// torque on the capture plan, free base) -> CONTACT (first contact_event; the same law) ->
// CAPTURED (target_state.latched: grasp measured from the capture event's robot state, the
// estimated target merged onto the end-effector; terminal, a success, in a scenario without a
// detumble phase) -> DETUMBLING (detumble plan of that capture:
// coordination control, base attitude held at the latch) -> STABILIZED (|w_T| below
// detumble.stop_rate_rad_s for detumble.hold_time_s). ABORTED on a fault, TIMEOUT at
// sim.end_time_s. After a terminal phase the controller keeps answering every step: STABILIZED
// keeps coordination control (the path holds the target at rest); ABORTED / TIMEOUT command the
// hold law (joint rates and base rate to zero, attitude held), or mode SAFE when the fault is a
// bad input state (nothing trustworthy to compute from).

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "grapple/bus/bus.hpp"
#include "grapple/bus/messages.hpp"
#include "grapple/capture/path.hpp"
#include "grapple/control/coordination.hpp"
#include "grapple/control/joint_tracking.hpp"
#include "grapple/participant/profile.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::controller_node {

struct NodeOptions {
  std::string scenario;
  bus::Vendor vendor = bus::Vendor::kCycloneDds;
  int domain = 0;
  std::string run_id;
  bus::NetworkOptions net;  // --iface / --peers
  // Take inputs only from writers whose participant announces the expected role in this run
  // (participant/one_writer.hpp; grapple-launch sets it). false: the first writer binds.
  bool strict_writers = false;
  double realtime = 0.0;  // 0: lockstep; X > 0: real time (command from the latest state)
  double wait_s = 60.0;   // longest wall wait for an input a step needs (state, plan, event)
  // After a terminal phase, keep commanding this long [s sim], then answer with an END command
  // (the plant applies it, publishes one more state and exits: docs/plant.md) and stop.
  // Negative: never end the run (answer every step until stopped).
  double end_after_terminal_s = 0.0;
  // Readers of actuator_command (the plant, and a logger) and of mission_status (a launcher, a
  // logger) to wait for before the first command: both topics are volatile or keep only the
  // latest, so a reader that matches late misses the start.
  int command_readers = 1;
  int status_readers = 0;
};

// "" if every field the controller uses is finite and sized for nj joints with a unit base
// quaternion, else the reason naming the topic, step, field and index ("robot_state step 3:
// q_rad[2] is nan").
std::string checkRobotState(const msg::RobotState& m, int nj);
std::string checkTargetState(const msg::TargetState& m);
// "" if the plan is usable for nj joints (sizes N*n, times increasing, finite values).
std::string checkCapturePlan(const msg::CapturePlan& p, int nj);
std::string checkDetumblePlan(const msg::DetumblePlan& p);


// The capture plan's joint trajectory, quintic Hermite between its samples (q, qd, qdd match
// the plan at every sample). Before the first sample: the first; after the last: held at the
// last angles, at rest.
class JointPlan {
 public:
  JointPlan() = default;
  explicit JointPlan(const msg::CapturePlan& p);  // checkCapturePlan first
  void sample(double t_s, control::JointReference& ref) const;
  double endTime() const { return t_.empty() ? 0.0 : t_.back(); }
  std::uint64_t id() const { return id_; }

 private:
  std::uint64_t id_ = 0;
  int nj_ = 0;
  std::vector<double> t_, q_, qd_, qdd_;
};

using msg::phaseName;  // mission.md names, shared (bus/messages.hpp)

// Running numbers of the mission as the controller saw them (printed as JSON by main).
struct Metrics {
  std::uint64_t steps = 0;
  double contact_time_s = -1.0;       // first touch (contact event)
  double capture_time_s = -1.0;       // latch (capture event)
  double detumble_T_s = 0.0;         // of the detumbler's plan (the path flown)
  double detumble_start_s = -1.0;     // sim time of the first coordination command
  double stabilized_time_s = -1.0;
  double max_approach_joint_err_rad = 0.0;  // |theta_d - theta|_inf during APPROACH / CONTACT
  double max_ee_pos_err_m = 0.0;      // |r_e_d - r_e| during DETUMBLING
  double max_ee_att_err = 0.0;        // |d eps_e| during DETUMBLING
  double max_ee_pos_err_t_s = -1.0;   // sim times of those peaks
  double max_ee_att_err_t_s = -1.0;
  double max_base_rate_after_capture_rad_s = 0.0;
  double max_base_rate_after_capture_1s_rad_s = 0.0;  // from 1 s after the latch on
  msg::Vec3 max_abs_ee_torque_T_Nm{};  // true target's Euler torque (plant), after the latch
  double final_target_rate_rad_s = 0.0;
  double final_base_rate_rad_s = 0.0;
  double contact_v0_m_s = 0.0;
  double contact_peak_force_N = 0.0;
  double predicted_fmax_N = 0.0;
  double predicted_contact_velocity_m_s = 0.0;
  double predicted_capture_time_s = 0.0;
};

std::string metricsJson(const Metrics& m, msg::Phase phase, const std::string& reason);

// The phase machine and the control laws, fed with messages; no DDS, no clock.
class Controller {
 public:
  explicit Controller(const scenario::Scenario& sc);

  msg::Phase phase() const { return phase_; }
  const std::string& reason() const { return reason_; }
  bool terminal() const;
  const Metrics& metrics() const { return metrics_; }

  // What the next step needs before it can be computed (the lockstep loop blocks on these).
  bool hasCapturePlan() const { return plan_ != nullptr; }
  bool hasCapture() const { return captured_; }
  bool hasDetumblePlan() const { return ref_ != nullptr; }
  std::uint32_t captureId() const { return capture_id_; }

  // Inputs. A bad plan aborts (reason names it). Returns true if the input was used.
  bool setCapturePlan(const msg::CapturePlan& p);
  void onContact(const msg::ContactEvent& e);
  bool onCapture(const msg::CaptureEvent& e);
  bool setDetumblePlan(const msg::DetumblePlan& p);
  // ABORTED with this reason (a plan or event that did not come in time, a bus problem).
  void abort(const std::string& reason, bool safe_mode = false);

  // One control step for the states of one plant step (same header.step). Fills out (header
  // step/time from the state; writer id and seq are the caller's). Returns true if the phase
  // changed during this call.
  bool step(const msg::RobotState& rs, const msg::TargetState& ts, msg::ActuatorCommand& out);

 private:
  void setPhase(msg::Phase p, std::string reason);
  void commandHold(const model::State& s, msg::ActuatorCommand& out);
  void buildCoordination(const msg::CaptureEvent& e);
  void fill(const Eigen::VectorXd& u, msg::ActuatorCommand& out) const;

  const scenario::Scenario& sc_;
  const model::Model& robot_;
  model::PointRef ee_;
  int nj_ = 0;
  double end_time_s_ = 0.0;
  control::JointTrackingSettings track_set_;
  control::JointTrackingData track_data_;
  control::JointReference jref_;
  control::CoordinationSettings coord_set_;
  std::unique_ptr<JointPlan> plan_;
  std::unique_ptr<control::CoordinationModel> coord_;
  std::unique_ptr<control::CoordinationData> coord_data_;
  std::unique_ptr<control::JointTrackingData> hold_data_;  // on the combined model
  std::unique_ptr<control::CoordinationReference> ref_;
  std::unique_ptr<control::CoordinationReference> coast_;  // latch -> detumble plan (real time)
  bool captured_ = false;
  std::uint32_t capture_id_ = 0;
  double path_start_s_ = 0.0;
  Eigen::Quaterniond q_hold_ = Eigen::Quaterniond::Identity();  // attitude held after the latch / abort
  bool hold_set_ = false;
  bool safe_mode_ = false;
  double below_since_s_ = -1.0;
  msg::Phase phase_ = msg::Phase::kInit;
  std::string reason_;
  Metrics metrics_;
};

struct RunSummary {
  msg::Phase phase = msg::Phase::kInit;
  std::string reason;
  Metrics metrics;
  std::uint64_t ignored_replans = 0;  // lockstep: capture re-plans not used (docs/controller.md)
  // Samples refused from a writer other than the run's one plant, capture planner or detumbler.
  std::uint64_t foreign_samples = 0;
  // Wall time of the step loop: wait (for a step's states and the plans/events it needs),
  // compute (checks and the control law), publish (command and status).
  participant::StepProfile profile;
};

// Runs until stop, or until the plant stops publishing (no state within wait_s after the first
// step). Throws on set-up failure (bad scenario, bus error, no plant within wait_s). A fault
// during the run is ABORTED in the summary (main turns it into exit 1).
RunSummary run(const NodeOptions& options, const std::atomic<bool>& stop);

}  // namespace grapple::controller_node

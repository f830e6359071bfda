// The mission's phase machine and its control laws (mission.md "Phases"), fed with project
// types (inputs.hpp): no DDS, no clock, no wire types. grapple-controller converts its messages
// and calls it (docs/controller.md); an in-process runner can call it the same way.
//
// Phases: INIT (no capture plan yet) -> APPROACH (joint-space computed torque on the capture
// plan, free base or attitude held per capture.base) -> CONTACT (first contact event; the same
// law) -> CAPTURED (the latch: grasp measured from the capture event's robot state, the estimated
// target merged onto the end-effector; terminal, a success, in a scenario without a detumble
// phase) -> DETUMBLING (detumble plan of that capture: coordination control, base attitude held
// at the latch) -> STABILIZED (|w_T| below detumble.stop_rate_rad_s for detumble.hold_time_s).
// ABORTED on a fault, TIMEOUT at sim.end_time_s. After a terminal phase it keeps answering
// every step: STABILIZED keeps coordination control (the path holds the target at rest);
// ABORTED / TIMEOUT command the hold law (joint rates and base rate to zero, attitude held), or
// SAFE when the fault is a bad input state (nothing trustworthy to compute from); and
// end_after_terminal_s after the terminal phase the answer is END (the plant ends the run).
//
// The mission's figures (measures.hpp) are measured here from the states stepped on, with the
// same code and key names as the launcher's summary (summary()).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "grapple/control/coordination.hpp"
#include "grapple/control/joint_tracking.hpp"
#include "grapple/mission/inputs.hpp"
#include "grapple/mission/joint_plan.hpp"
#include "grapple/mission/measures.hpp"
#include "grapple/mission/phase.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::mission {

struct ControllerOptions {
  // Lockstep (false): only the first capture plan is flown (planned from step 0's state while
  // the plant waits there; a re-plan's arrival step depends on wall time, so using it would
  // break determinism). Real time: the newest plan replaces the old one until the latch.
  bool realtime = false;
  // After a terminal phase, keep commanding this long [s sim], then answer END. Negative: never.
  double end_after_terminal_s = 0.0;
};

// The control law's own view of its tracking (the mission's figures are in Measures).
struct LawMetrics {
  std::uint64_t steps = 0;
  double max_approach_joint_err_rad = 0.0;  // |theta_d - theta|_inf during APPROACH / CONTACT
  double max_ee_pos_err_m = 0.0;            // |r_e_d - r_e| during DETUMBLING, on its estimate
  double max_ee_att_err = 0.0;              // |d eps_e| during DETUMBLING
  double max_ee_pos_err_t_s = -1.0;         // sim times of those peaks
  double max_ee_att_err_t_s = -1.0;
  double detumble_start_s = -1.0;           // sim time of the first coordination command
  std::uint64_t ignored_replans = 0;        // lockstep: capture re-plans not flown
};

class Controller {
 public:
  explicit Controller(const scenario::Scenario& sc, ControllerOptions options = {});

  Phase phase() const { return phase_; }
  const std::string& reason() const { return reason_; }
  bool terminal() const;
  // The run is over: the last answer was END.
  bool ended() const { return ended_; }
  const LawMetrics& lawMetrics() const { return law_; }
  const Measures& measures() const { return measures_; }

  // What the next step needs before it can be computed (a lockstep loop blocks on these).
  bool hasCapturePlan() const { return plan_ != nullptr; }
  bool hasCapture() const { return captured_; }
  bool hasDetumblePlan() const { return ref_ != nullptr; }
  std::uint32_t captureId() const { return capture_id_; }
  bool contactSeen() const { return measures_.observations().contact_time_s.has_value(); }  // the first touch came

  // Inputs. Each returns true if it was used.
  // A capture plan is flown or ignored per ControllerOptions::realtime (ignored: counted in
  // lawMetrics().ignored_replans); one that fails checkCapturePlan aborts (refused). After the
  // latch or a terminal phase plans are refused.
  enum class Offer : std::uint8_t { kFlown, kIgnored, kRefused };
  Offer offerCapturePlan(const CapturePlan& p);
  void onContact(const ContactEvent& e);
  bool onCapture(const CaptureEvent& e);
  // The plan of this capture; a rejected plan aborts with its reason.
  bool setDetumblePlan(const DetumblePlan& p);
  // ABORTED with this reason (a plan or event that did not come in time, a bad input).
  // safe_mode: the fault is in the input states, answer SAFE from now on.
  void abort(const std::string& reason, bool safe_mode = false);

  // One control step for the plant's states of one step (same step). Returns the command.
  const Command& step(const RobotSample& robot, const TargetSample& target);
  // A step whose states cannot be used (the edge found them malformed: `why`): ABORTED in
  // SAFE, answered with a SAFE command.
  const Command& stepUnusable(std::uint64_t step, double t_s, const std::string& why);

  // The controller's summary: phase, reason, steps, the mission's measured keys (mission.md
  // names, summary_keys.hpp) and, under "law", the law's own figures.
  nlohmann::ordered_json summary() const;

 private:
  void setPhase(Phase p, std::string reason, double t_s);
  void commandHold(const model::State& s);
  void commandZero(CommandMode mode);
  void buildCoordination(const CaptureEvent& e);
  void stepLaws(const model::State& s, const TargetSample& ts, double t);
  void finish(double t);

  const scenario::Scenario& sc_;
  const model::Model& robot_;
  ControllerOptions options_;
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
  bool ended_ = false;
  double below_since_s_ = -1.0;
  std::optional<double> terminal_since_s_;
  Phase phase_ = Phase::kInit;
  std::string reason_;
  Command cmd_;
  LawMetrics law_;
  Measures measures_;
};

}  // namespace grapple::mission

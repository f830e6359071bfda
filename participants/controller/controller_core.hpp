#pragma once
// The controller's side of the step protocol without a bus (docs/controller.md): the message
// checks, the conversions to and from mission::Controller, what a step still needs before it
// can be answered (lockstep waits for it), the answer and the mission status. grapple-controller
// (controller_node.hpp) takes the inputs off the bus, waits and writes; grapple-analyze mission
// hands it the other cores' samples in one process.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "grapple/bus/messages.hpp"
#include "grapple/mission/controller.hpp"
#include "grapple/model/model.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::controller_node {

// "" if every field the controller uses is finite and sized for nj joints with a unit base
// quaternion, else the reason naming the topic, step, field and index ("robot_state step 3:
// q_rad[2] is nan").
std::string checkRobotState(const msg::RobotState& m, int nj);
std::string checkTargetState(const msg::TargetState& m);
// "" if the plan is usable for nj joints (sizes N*n, times increasing, finite values).
std::string checkCapturePlan(const msg::CapturePlan& p, int nj);
std::string checkDetumblePlan(const msg::DetumblePlan& p);

// Where the mission status samples go: header step and time set, the writer stamps the rest.
using StatusSink = std::function<void(msg::MissionStatus&)>;

class Core {
 public:
  // `sc` outlives the core. Prints the phase changes (on `out`; ABORTED on stderr) and, at a
  // terminal phase, the mission summary line.
  Core(const scenario::Scenario& sc, mission::ControllerOptions options, StatusSink status, std::FILE* out = stdout);

  // Inputs, as they arrive (each from its run's one writer: the caller's guard).
  void offerCapturePlan(const msg::CapturePlan& p);
  void onContact(const msg::ContactEvent& e);
  void storeCapture(const msg::CaptureEvent& e) { captures_.emplace(e.capture_id, e); }
  void storeDetumblePlan(const msg::DetumblePlan& p) { dplans_.emplace(p.capture_id, p); }

  // A step's states: checked (a bad one aborts the mission, SAFE), its time and rates kept for
  // the status.
  void begin(const msg::StepState& s);
  // What the step begun still needs, in the order lockstep waits for it: the capture plan
  // (before the first answer), the capture event of a latched state (its contact event first),
  // the detumble plan of the capture.
  bool needsCapturePlan() const { return !ctl_.terminal() && !ctl_.hasCapturePlan(); }
  bool needsCapture(const msg::TargetState& t) const { return !ctl_.terminal() && t.latched && !ctl_.hasCapture(); }
  bool hasCaptureEvent() const { return !captures_.empty(); }
  bool needsDetumblePlan() const { return !ctl_.terminal() && ctl_.hasCapture() && !ctl_.hasDetumblePlan(); }
  bool hasDetumblePlanOfCapture() const { return dplans_.count(ctl_.captureId()) > 0; }
  // The first capture event held, checked and handed to the mission (a bad one aborts it); none
  // held: nothing.
  void takeCapture(std::uint64_t step);
  // The detumble plan of the capture, checked (a rejected or bad one aborts the mission).
  void takeDetumblePlan();
  // Ends the mission for want of an input (lockstep: a wait that ran out), naming it.
  void abort(const std::string& why) { ctl_.abort(why); }

  // The command answering the step begun (header step and time set; the writer stamps the
  // rest). Then reportStatus: the status goes out when the phase changed and once per second
  // of sim time.
  const msg::ActuatorCommand& answer(std::uint64_t step);
  void reportStatus(std::uint64_t step) {
    if (!published_ || *published_ != ctl_.phase() || step % status_every_ == 0) publishStatus(step, cur_time_);
  }
  // The last status, at the end of the run (step: the last answered).
  void finalStatus(std::uint64_t step) { publishStatus(step, cur_time_); }

  const mission::Controller& mission() const { return ctl_; }
  double time_s() const { return cur_time_; }

 private:
  void publishStatus(std::uint64_t step, double t);
  void syncStatus(std::uint64_t step, double t) {
    if (!published_ || *published_ != ctl_.phase()) publishStatus(step, t);
  }

  const scenario::Scenario& sc_;
  mission::Controller ctl_;
  const model::Model& robot_;
  const int nj_;
  const std::uint64_t status_every_;  // 1 Hz sim
  StatusSink status_;
  std::FILE* out_;
  std::map<std::uint32_t, msg::CaptureEvent> captures_;
  std::map<std::uint32_t, msg::DetumblePlan> dplans_;
  std::optional<msg::Phase> published_;
  const msg::StepState* state_ = nullptr;  // the step begun
  std::string bad_;                        // why its states are unusable ("" when usable)
  double cur_time_ = 0.0, last_w_T_ = 0.0, last_w_B_ = 0.0;
  msg::ActuatorCommand cmd_;
};

}  // namespace grapple::controller_node

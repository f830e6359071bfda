// grapple-controller: the message checks and the loop on the bus around mission::Controller.
// docs/controller.md.
#include "controller_node.hpp"
#include "grapple/participant/heartbeat.hpp"
#include "grapple/participant/discovery.hpp"
#include "grapple/participant/acks.hpp"
#include "grapple/participant/mission_convert.hpp"
#include "grapple/participant/one_writer.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>

#include "grapple/detumble/detumble.hpp"

namespace grapple::controller_node {
namespace {

using Clock = std::chrono::steady_clock;

// The loop on the bus around mission::Controller: takes the plant's states, events and plans,
// checks and converts them, blocks in lockstep on what a step needs, writes the answer and the
// mission status. One object per run (run() below).
class Loop {
 public:
  Loop(const NodeOptions& o, const std::atomic<bool>& stop)
      : o_(o),
        stop_(stop),
        sc_(scenario::loadScenario(o.scenario)),
        realtime_(o.realtime > 0),
        core_(sc_, {.realtime = realtime_, .end_after_terminal_s = o.end_after_terminal_s},
              [this](msg::MissionStatus& st) { status_w_->publish(st, st.header.step, st.header.sim_time_s); }),
        ctl_(core_.mission()),
        wait_(std::chrono::milliseconds(static_cast<long long>(o.wait_s * 1000))),
        period_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / sc_.control.rate_hz))),
        participant_(bus::Participant::open(o.participantOptions("controller"))),
        step_r_(participant_->createReader(bus::kStepState)),  // robot + target state of a step, one sample
        contact_r_(participant_->createReader(bus::kContactEvent)),
        capture_r_(participant_->createReader(bus::kCaptureEvent)),
        cplan_r_(participant_->createReader(bus::kCapturePlan)),
        dplan_r_(participant_->createReader(bus::kDetumblePlan)),
        cmd_w_(participant_->createWriter(bus::kActuatorCommand)),
        status_w_(participant_->createWriter(bus::kMissionStatus)),
        // Every input from its run's one participant of that role; another writer's samples are
        // refused (RunSummary::foreign_samples), each stranger reported once.
        from_plant_states_(std::string(bus::kStepState.name), "states", "the controller", "plant", o.strict_writers),
        from_plant_contacts_(std::string(bus::kContactEvent.name), "contact events", "the controller", "plant",
                             o.strict_writers),
        from_plant_captures_(std::string(bus::kCaptureEvent.name), "capture events", "the controller", "plant",
                             o.strict_writers),
        from_capture_planner_(std::string(bus::kCapturePlan.name), "capture plans", "the controller", "capture-planner",
                              o.strict_writers),
        from_detumbler_(std::string(bus::kDetumblePlan.name), "detumble plans", "the controller", "detumbler",
                        o.strict_writers),
        report_(participant::stderrReport("grapple-controller")),
        heartbeat_(*participant_, "controller") {
    // Every input on one wait-set (the vendor's own wait primitive: a sample on any reader
    // wakes it at once; never a sleep or a timed poll).
    ws_ = participant_->createWaitSet();
    in_step_ = ws_->attach(*step_r_);
    in_contact_ = ws_->attach(*contact_r_);
    in_capture_ = ws_->attach(*capture_r_);
    in_cplan_ = ws_->attach(*cplan_r_);
    in_dplan_ = ws_->attach(*dplan_r_);
  }

  RunSummary run();

 private:
  void waitForPeers();
  void handleContact(const msg::ContactEvent& e) { core_.onContact(e); }
  void storeStep(const msg::StepState& m);
  void storeCapture(const msg::CaptureEvent& e) { core_.storeCapture(e); }
  void storeDetumblePlan(const msg::DetumblePlan& p) { core_.storeDetumblePlan(p); }
  void acceptCapturePlan(const msg::CapturePlan& p) { core_.offerCapturePlan(p); }
  template <class R, class S, class H>
  void drain(R& reader, participant::OneWriter& guard, S& sample, H handle);
  void drainEventsAndPlans();
  void takeReady(const bus::ReadySet& ready);
  template <class Ready>
  bool waitFor(const Ready& ready, Clock::duration limit);
  std::optional<std::uint64_t> nextStep();
  void gatherInputs(std::uint64_t step, const msg::TargetState& tg);
  bool answer(std::uint64_t step);

  const NodeOptions& o_;
  const std::atomic<bool>& stop_;
  const scenario::Scenario sc_;
  const bool realtime_;
  Core core_;  // writes its status through status_w_ (created below, before the first status)
  const mission::Controller& ctl_;
  const std::chrono::milliseconds wait_;
  // Real time: an event that belongs to a state already here (the capture event of a latched
  // state) is waited for at most one control period.
  const Clock::duration period_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Reader<msg::StepState>> step_r_;
  std::unique_ptr<bus::Reader<msg::ContactEvent>> contact_r_;
  std::unique_ptr<bus::Reader<msg::CaptureEvent>> capture_r_;
  std::unique_ptr<bus::Reader<msg::CapturePlan>> cplan_r_;
  std::unique_ptr<bus::Reader<msg::DetumblePlan>> dplan_r_;
  std::unique_ptr<bus::Writer<msg::ActuatorCommand>> cmd_w_;
  std::unique_ptr<bus::Writer<msg::MissionStatus>> status_w_;
  participant::OneWriter from_plant_states_, from_plant_contacts_, from_plant_captures_, from_capture_planner_,
      from_detumbler_;
  std::function<void(bool, const std::string&)> report_;
  participant::Heartbeat heartbeat_;  // from waitFor and each answer
  std::unique_ptr<bus::WaitSet> ws_;
  int in_step_ = 0, in_contact_ = 0, in_capture_ = 0, in_cplan_ = 0, in_dplan_ = 0;

  RunSummary sum_;
  std::map<std::uint64_t, msg::StepState> steps_;  // the plant's states, by step
  std::optional<msg::ActuatorCommand> last_cmd_;
  std::uint64_t k_ = 0;  // the next step to answer
  bool answered_any_ = false;
  msg::StepState ss_;
  msg::ContactEvent ce_;
  msg::CaptureEvent cap_;
  msg::CapturePlan cp_;
  msg::DetumblePlan dp_;
  msg::ActuatorCommand cmd_;
};

// Discovery waits in 100 ms slices, so that a stop signal (the launcher tearing a failed start
// down) is honoured at once rather than after --wait-s.
void Loop::waitForPeers() {
  const auto matched = [&](auto& endpoint, int count) {
    if (participant::waitForMatchUnlessStopped(endpoint, count, wait_, &stop_)) return true;
    if (stop_) throw std::runtime_error("stopped by a signal before the run started");
    return false;
  };
  if (!matched(*step_r_, 1))
    throw std::runtime_error(fmt::format("no writer of grapple/step_state (the plant) within --wait-s {} s ({})",
                                         o_.wait_s, step_r_->describe()));
  if (!matched(*cmd_w_, 1))
    throw std::runtime_error(fmt::format("no reader of grapple/actuator_command (the plant) within --wait-s {} s ({})",
                                         o_.wait_s, cmd_w_->describe()));
  if (o_.command_readers > 1 && !matched(*cmd_w_, o_.command_readers))
    std::fprintf(stderr, "grapple-controller: warning: fewer than %d readers of grapple/actuator_command within %g s (%s)\n",
                 o_.command_readers, o_.wait_s, cmd_w_->describe().c_str());
  if (o_.status_readers > 0 && !matched(*status_w_, o_.status_readers))
    std::fprintf(stderr, "grapple-controller: warning: fewer than %d readers of grapple/mission_status within %g s (%s)\n",
                 o_.status_readers, o_.wait_s, status_w_->describe().c_str());
}

// States, by step. Lockstep: a re-sent state of the step already answered gets the same
// command again (the plant re-sends step 0 until a command arrives).
void Loop::storeStep(const msg::StepState& m) {
  if (!realtime_ && m.header.step < k_) {
    if (last_cmd_ && m.header.step == last_cmd_->header.step) cmd_w_->write(*last_cmd_);
    return;
  }
  if (realtime_ && answered_any_ && m.header.step < k_) return;
  steps_[m.header.step] = m;
}

// Takes every sample a reader holds, handing each of its run's writer (`guard`) to `handle`.
template <class R, class S, class H>
void Loop::drain(R& reader, participant::OneWriter& guard, S& sample, H handle) {
  while (reader->take(sample, std::chrono::nanoseconds(0))) {
    if (!guard.accept(*participant_, *reader, sample.header.writer_id, report_)) {
      ++sum_.foreign_samples;
      continue;
    }
    (this->*handle)(sample);
  }
}

void Loop::drainEventsAndPlans() {
  drain(contact_r_, from_plant_contacts_, ce_, &Loop::handleContact);
  drain(capture_r_, from_plant_captures_, cap_, &Loop::storeCapture);
  drain(cplan_r_, from_capture_planner_, cp_, &Loop::acceptCapturePlan);
  drain(dplan_r_, from_detumbler_, dp_, &Loop::storeDetumblePlan);
}

void Loop::takeReady(const bus::ReadySet& ready) {
  if (ready.contains(in_step_)) drain(step_r_, from_plant_states_, ss_, &Loop::storeStep);
  if (ready.contains(in_contact_)) drain(contact_r_, from_plant_contacts_, ce_, &Loop::handleContact);
  if (ready.contains(in_capture_)) drain(capture_r_, from_plant_captures_, cap_, &Loop::storeCapture);
  if (ready.contains(in_cplan_)) drain(cplan_r_, from_capture_planner_, cp_, &Loop::acceptCapturePlan);
  if (ready.contains(in_dplan_)) drain(dplan_r_, from_detumbler_, dp_, &Loop::storeDetumblePlan);
}

// Blocks until ready() holds, taking and handling whatever arrives on any input meanwhile; the
// wall deadline is the limit, the stop flag is looked at every 100 ms (a deadline for Ctrl-C,
// not a poll for data).
template <class Ready>
bool Loop::waitFor(const Ready& ready, Clock::duration limit) {
  const auto deadline = Clock::now() + limit;
  while (!ready() && !stop_) {
    heartbeat_.beat();
    const auto now = Clock::now();
    if (now >= deadline) break;
    takeReady(ws_->waitUntil(std::min<Clock::time_point>(deadline, now + std::chrono::milliseconds(100))));
  }
  return ready();
}

// The step to answer. Lockstep: step k (waiting on every input at once). Real time: the newest
// state not older than k. None: nothing within --wait-s.
std::optional<std::uint64_t> Loop::nextStep() {
  drain(step_r_, from_plant_states_, ss_, &Loop::storeStep);
  if (!realtime_) {
    // Before the first answer, the first step seen: step 0 at the start of a run; a later one
    // for a controller restarted mid-run (the plant re-sends the state it waits on), whose
    // mission is then rebuilt from the transient-local plans and events as they come.
    if (!waitFor([&] { return steps_.count(k_) > 0 || (!answered_any_ && !steps_.empty()); }, wait_))
      return std::nullopt;
    if (!answered_any_ && steps_.count(k_) == 0) {
      k_ = steps_.begin()->first;
      std::printf("grapple-controller: joined the run at step %llu (t = %.3f s)\n", static_cast<unsigned long long>(k_),
                  steps_.begin()->second.robot.header.sim_time_s);
      std::fflush(stdout);
    }
    return k_;
  }
  if (!waitFor([&] { return !steps_.empty(); }, wait_)) return std::nullopt;
  drain(step_r_, from_plant_states_, ss_, &Loop::storeStep);
  return steps_.rbegin()->first;
}

// What this step needs before it can be answered: lockstep blocks on it, real time uses what
// has come.
void Loop::gatherInputs(std::uint64_t step, const msg::TargetState& tg) {
  if (core_.needsCapturePlan() && !realtime_) {
    if (!waitFor([&] { return !core_.needsCapturePlan(); }, wait_) && !stop_)
      core_.abort(fmt::format("no capture plan within --wait-s {} s", o_.wait_s));
  }
  if (core_.needsCapture(tg)) {
    // A latch follows a touch: its contact event first, so the phases come in order (touch and
    // latch can fall into one control step; events and states are other writers).
    const auto have = [&] { return core_.hasCaptureEvent(); };
    if (!realtime_) waitFor([&] { return ctl_.contactSeen(); }, wait_);
    if (realtime_) waitFor(have, period_);
    if (!realtime_ && !waitFor(have, wait_) && !stop_)
      core_.abort(fmt::format("target latched at step {} but no capture event within --wait-s {} s", step, o_.wait_s));
    core_.takeCapture(step);
  }
  if (core_.needsDetumblePlan()) {
    if (!realtime_ && !waitFor([&] { return core_.hasDetumblePlanOfCapture(); }, wait_) && !stop_)
      core_.abort(fmt::format("no detumble plan for capture {} within --wait-s {} s", ctl_.captureId(), o_.wait_s));
    core_.takeDetumblePlan();
  }
}

// Computes and writes the command of this step (and the status). Returns true when it was the
// run's last (END).
bool Loop::answer(std::uint64_t step) {
  participant::StepProfile& prof = sum_.profile;
  cmd_ = core_.answer(step);
  cmd_w_->stamp(cmd_.header, cmd_.header.step, cmd_.header.sim_time_s);
  prof.lap(prof.compute_s);
  cmd_w_->write(cmd_);
  last_cmd_ = cmd_;
  answered_any_ = true;
  heartbeat_.step(step, cmd_.header.sim_time_s);
  heartbeat_.beat();
  core_.reportStatus(step);
  prof.lap(prof.publish_s);
  ++prof.steps;
  return ctl_.ended();
}

RunSummary Loop::run() {
  waitForPeers();
  participant::StepProfile& prof = sum_.profile;
  while (!stop_) {
    prof.start();
    const std::optional<std::uint64_t> step = nextStep();
    if (stop_) break;
    drainEventsAndPlans();  // events and plans that came with (or before) this step's states
    if (!step) {
      if (!answered_any_)
        throw std::runtime_error(fmt::format("no step_state of step {} within --wait-s {} s ({})", k_,
                                             o_.wait_s, step_r_->describe()));
      std::printf("grapple-controller: no state for %.3g s after step %llu: the plant has stopped\n", o_.wait_s,
                  static_cast<unsigned long long>(k_ - 1));
      break;
    }
    const msg::StepState& state = steps_[*step];
    core_.begin(state);
    gatherInputs(*step, state.target);
    if (stop_) break;
    prof.lap(prof.wait_s);
    const bool end_run = answer(*step);
    k_ = *step + 1;
    steps_.erase(steps_.begin(), steps_.upper_bound(*step));
    if (end_run) {
      std::printf("grapple-controller: ended the run at step %llu (t = %.3f s)\n", static_cast<unsigned long long>(*step),
                  core_.time_s());
      break;
    }
  }
  if (answered_any_) core_.finalStatus(k_ - 1);
  sum_.phase = ctl_.phase();
  sum_.reason = ctl_.reason();
  sum_.mission = ctl_.summary();
  participant::waitForAcknowledgments(stop_.load(), *cmd_w_, *status_w_);
  return sum_;
}

}  // namespace

RunSummary run(const NodeOptions& o, const std::atomic<bool>& stop) {
  if (!(std::isfinite(o.wait_s) && o.wait_s > 0))
    throw std::invalid_argument(fmt::format("--wait-s must be > 0, got {}", o.wait_s));
  Loop loop(o, stop);
  return loop.run();
}

}  // namespace grapple::controller_node

// grapple-controller: the message checks and the loop on the bus around mission::Controller.
// docs/controller.md.
#include "controller_node.hpp"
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

// First non-finite entry of a named array, as "<name>[i] is <value>".
template <class V>
std::string firstBad(const V& v, const char* name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return fmt::format("{}[{}] is {}", name, i, v[i]);
  return "";
}

std::string checkPose(const msg::Pose& p, const char* name) {
  if (auto s = firstBad(p.position_m, "position_m"); !s.empty()) return fmt::format("{}.{}", name, s);
  if (auto s = firstBad(p.orientation, "orientation"); !s.empty()) return fmt::format("{}.{}", name, s);
  const double n = std::sqrt(p.orientation[0] * p.orientation[0] + p.orientation[1] * p.orientation[1] +
                             p.orientation[2] * p.orientation[2] + p.orientation[3] * p.orientation[3]);
  if (std::abs(n - 1.0) > 1e-6) return fmt::format("{}.orientation has norm {} (not unit)", name, n);
  return "";
}
std::string checkTwist(const msg::Twist& t, const char* name) {
  if (auto s = firstBad(t.linear_m_s, "linear_m_s"); !s.empty()) return fmt::format("{}.{}", name, s);
  if (auto s = firstBad(t.angular_rad_s, "angular_rad_s"); !s.empty()) return fmt::format("{}.{}", name, s);
  return "";
}

}  // namespace

std::string checkRobotState(const msg::RobotState& m, int nj) {
  const std::string where = fmt::format("robot_state step {} from '{}'", m.header.step, m.header.writer_id);
  if (m.q_rad.size() != static_cast<std::size_t>(nj) || m.qd_rad_s.size() != static_cast<std::size_t>(nj))
    return fmt::format("{}: {} joint angles and {} rates, the robot has {} joints", where, m.q_rad.size(),
                       m.qd_rad_s.size(), nj);
  for (const std::string& s : {firstBad(m.q_rad, "q_rad"), firstBad(m.qd_rad_s, "qd_rad_s"),
                               checkPose(m.base_pose_I, "base_pose_I"), checkTwist(m.base_twist_I, "base_twist_I"),
                               std::isfinite(m.header.sim_time_s) ? std::string() : std::string("header.sim_time_s is not finite")})
    if (!s.empty()) return where + ": " + s;
  return "";
}

std::string checkTargetState(const msg::TargetState& m) {
  const std::string where = fmt::format("target_state step {} from '{}'", m.header.step, m.header.writer_id);
  for (const std::string& s : {checkPose(m.pose_I, "pose_I"), checkTwist(m.twist_I, "twist_I"),
                               firstBad(m.euler_torque_T_Nm, "euler_torque_T_Nm")})
    if (!s.empty()) return where + ": " + s;
  return "";
}

std::string checkCapturePlan(const msg::CapturePlan& p, int nj) {
  const std::string why = mission::checkCapturePlan(participant::capturePlanFromMsg(p), nj);
  return why.empty() ? why : fmt::format("capture plan {} from '{}': {}", p.plan_id, p.header.writer_id, why);
}

std::string checkDetumblePlan(const msg::DetumblePlan& p) {
  const std::string where = fmt::format("detumble plan {} from '{}'", p.plan_id, p.header.writer_id);
  if (p.degree < static_cast<std::uint32_t>(detumble::kMinDegree) || p.degree > static_cast<std::uint32_t>(detumble::kMaxDegree))
    return fmt::format("{}: degree {} outside [{}, {}]", where, p.degree, detumble::kMinDegree, detumble::kMaxDegree);
  if (p.control_points_rad.size() != 3u * (p.degree + 1))
    return fmt::format("{}: {} control point values, expected {}", where, p.control_points_rad.size(), 3u * (p.degree + 1));
  if (auto s = firstBad(p.control_points_rad, "control_points_rad"); !s.empty()) return where + ": " + s;
  if (!(std::isfinite(p.T_s) && p.T_s > 0)) return fmt::format("{}: T_s is {}", where, p.T_s);
  if (!std::isfinite(p.start_time_s)) return fmt::format("{}: start_time_s is {}", where, p.start_time_s);
  return "";
}


// ---------------------------------------------------------------------------------------------
namespace {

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
        ctl_(sc_, {.realtime = realtime_, .end_after_terminal_s = o.end_after_terminal_s}),
        robot_(*sc_.robot.model),
        nj_(robot_.nj()),
        status_every_(static_cast<std::uint64_t>(std::max(1, static_cast<int>(std::lround(sc_.control.rate_hz))))),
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
        report_(participant::stderrReport("grapple-controller")) {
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
  void publishStatus(std::uint64_t step, double t);
  void syncStatus(std::uint64_t step, double t) {
    if (!published_ || *published_ != ctl_.phase()) publishStatus(step, t);
  }
  void acceptCapturePlan(const msg::CapturePlan& p);
  void handleContact(const msg::ContactEvent& e) {
    ctl_.onContact(participant::contactFromMsg(e));
    syncStatus(e.header.step, e.header.sim_time_s);
  }
  void storeStep(const msg::StepState& m);
  void storeCapture(const msg::CaptureEvent& e) { captures_.emplace(e.capture_id, e); }
  void storeDetumblePlan(const msg::DetumblePlan& p) { dplans_.emplace(p.capture_id, p); }
  template <class R, class S, class H>
  void drain(R& reader, participant::OneWriter& guard, S& sample, H handle);
  void drainEventsAndPlans();
  void takeReady(const bus::ReadySet& ready);
  template <class Ready>
  bool waitFor(const Ready& ready, Clock::duration limit);
  std::optional<std::uint64_t> nextStep();
  void gatherInputs(std::uint64_t step, const msg::TargetState& tg);
  void takeCapture(std::uint64_t step);
  void takeDetumblePlan();
  bool answer(std::uint64_t step, const msg::StepState& state, const std::string& bad);

  const NodeOptions& o_;
  const std::atomic<bool>& stop_;
  const scenario::Scenario sc_;
  const bool realtime_;
  mission::Controller ctl_;
  const model::Model& robot_;
  const int nj_;
  const std::uint64_t status_every_;  // 1 Hz sim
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
  std::unique_ptr<bus::WaitSet> ws_;
  int in_step_ = 0, in_contact_ = 0, in_capture_ = 0, in_cplan_ = 0, in_dplan_ = 0;

  RunSummary sum_;
  std::map<std::uint64_t, msg::StepState> steps_;  // the plant's states, by step
  std::map<std::uint32_t, msg::CaptureEvent> captures_;
  std::map<std::uint32_t, msg::DetumblePlan> dplans_;
  std::optional<msg::ActuatorCommand> last_cmd_;
  std::optional<msg::Phase> published_;
  std::uint64_t k_ = 0;  // the next step to answer
  double cur_time_ = 0.0, last_w_T_ = 0.0, last_w_B_ = 0.0;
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

void Loop::publishStatus(std::uint64_t step, double t) {
  msg::MissionStatus st;
  status_w_->stamp(st.header, step, t);
  st.phase = ctl_.phase();
  st.reason = ctl_.reason();
  st.target_rate_rad_s = last_w_T_;
  st.base_rate_rad_s = last_w_B_;
  status_w_->write(st);
  if (!published_ || *published_ != ctl_.phase()) {
    std::fprintf(ctl_.phase() == msg::Phase::kAborted ? stderr : stdout, "grapple-controller: %s at step %llu (t = %.3f s): %s\n",
                 phaseName(ctl_.phase()), static_cast<unsigned long long>(step), t, ctl_.reason().c_str());
    if (ctl_.terminal()) std::printf("grapple-controller: summary %s\n", ctl_.summary().dump().c_str());
    std::fflush(stdout);
    std::fflush(stderr);
  }
  published_ = ctl_.phase();
}

void Loop::acceptCapturePlan(const msg::CapturePlan& p) {
  switch (ctl_.offerCapturePlan(participant::capturePlanFromMsg(p))) {
    case mission::Controller::Offer::kFlown:
      std::printf("grapple-controller: using capture plan %llu (planned at step %llu)\n",
                  static_cast<unsigned long long>(p.plan_id), static_cast<unsigned long long>(p.header.step));
      break;
    case mission::Controller::Offer::kIgnored:
      std::printf("grapple-controller: lockstep: capture re-plan %llu (from step %llu) not used\n",
                  static_cast<unsigned long long>(p.plan_id), static_cast<unsigned long long>(p.header.step));
      break;
    case mission::Controller::Offer::kRefused: break;
  }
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
    if (waitFor([&] { return steps_.count(k_) > 0; }, wait_)) return k_;
    return std::nullopt;
  }
  if (!waitFor([&] { return !steps_.empty(); }, wait_)) return std::nullopt;
  drain(step_r_, from_plant_states_, ss_, &Loop::storeStep);
  return steps_.rbegin()->first;
}

// What this step needs before it can be answered: lockstep blocks on it, real time uses what
// has come.
void Loop::gatherInputs(std::uint64_t step, const msg::TargetState& tg) {
  if (!ctl_.terminal() && !ctl_.hasCapturePlan() && !realtime_) {
    if (!waitFor([&] { return ctl_.hasCapturePlan() || ctl_.terminal(); }, wait_) && !ctl_.terminal() && !stop_)
      ctl_.abort(fmt::format("no capture plan within --wait-s {} s", o_.wait_s));
  }
  if (!ctl_.terminal() && tg.latched && !ctl_.hasCapture()) takeCapture(step);
  if (!ctl_.terminal() && ctl_.hasCapture() && !ctl_.hasDetumblePlan()) takeDetumblePlan();
}

void Loop::takeCapture(std::uint64_t step) {
  // A latch follows a touch: its contact event first, so the phases come in order (touch and
  // latch can fall into one control step; events and states are other writers).
  if (!realtime_) waitFor([&] { return ctl_.contactSeen(); }, wait_);
  const auto have = [&] { return !captures_.empty(); };
  if (realtime_) waitFor(have, period_);
  if (!realtime_ && !waitFor(have, wait_) && !stop_)
    ctl_.abort(fmt::format("target latched at step {} but no capture event within --wait-s {} s", step, o_.wait_s));
  if (have()) {
    const msg::CaptureEvent& e = captures_.begin()->second;
    std::string why = checkRobotState(e.robot, nj_);
    if (why.empty()) why = checkTargetState(e.target);
    if (!why.empty()) ctl_.abort(fmt::format("capture event {}: {}", e.capture_id, why), true);
    else ctl_.onCapture(participant::captureFromMsg(robot_, sc_.robot.endEffector(), e));
  }
  syncStatus(step, cur_time_);
}

void Loop::takeDetumblePlan() {
  const auto have = [&] { return dplans_.count(ctl_.captureId()) > 0; };
  if (!realtime_ && !waitFor(have, wait_) && !stop_)
    ctl_.abort(fmt::format("no detumble plan for capture {} within --wait-s {} s", ctl_.captureId(), o_.wait_s));
  if (!have()) return;
  const msg::DetumblePlan& p = dplans_[ctl_.captureId()];
  const std::string why = p.rejected_reason.empty() ? checkDetumblePlan(p) : std::string();
  if (!why.empty()) ctl_.abort(why);
  else ctl_.setDetumblePlan(participant::detumblePlanFromMsg(p));
}

// Computes and writes the command of this step (and the status). Returns true when it was the
// run's last (END).
bool Loop::answer(std::uint64_t step, const msg::StepState& state, const std::string& bad) {
  participant::StepProfile& prof = sum_.profile;
  syncStatus(step, cur_time_);
  const mission::Command& c =
      bad.empty() ? ctl_.step(participant::robotSampleFromMsg(robot_, state.robot), participant::targetSampleFromMsg(state.target))
                  : ctl_.stepUnusable(step, cur_time_, bad);
  participant::commandToMsg(c, cmd_);
  cmd_w_->stamp(cmd_.header, cmd_.header.step, cmd_.header.sim_time_s);
  prof.lap(prof.compute_s);
  cmd_w_->write(cmd_);
  last_cmd_ = cmd_;
  answered_any_ = true;
  if (!published_ || *published_ != ctl_.phase() || step % status_every_ == 0) publishStatus(step, cur_time_);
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
    cur_time_ = state.robot.header.sim_time_s;
    const msg::Vec3& w_T = state.target.twist_I.angular_rad_s;
    const msg::Vec3& w_B = state.robot.base_twist_I.angular_rad_s;
    last_w_T_ = std::hypot(w_T[0], w_T[1], w_T[2]);
    last_w_B_ = std::hypot(w_B[0], w_B[1], w_B[2]);
    std::string bad = checkRobotState(state.robot, nj_);
    if (bad.empty()) bad = checkTargetState(state.target);
    if (!bad.empty()) ctl_.abort(bad, true);
    gatherInputs(*step, state.target);
    if (stop_) break;
    prof.lap(prof.wait_s);
    const bool end_run = answer(*step, state, bad);
    k_ = *step + 1;
    steps_.erase(steps_.begin(), steps_.upper_bound(*step));
    if (end_run) {
      std::printf("grapple-controller: ended the run at step %llu (t = %.3f s)\n", static_cast<unsigned long long>(*step),
                  cur_time_);
      break;
    }
  }
  if (answered_any_) publishStatus(k_ - 1, cur_time_);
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

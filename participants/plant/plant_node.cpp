// grapple-plant's loop: publish the state of step k, get the command of step k (lockstep) or
// the latest one (real time, zero-order hold, watchdog), apply it, step the plant one control
// period, publish events. docs/plant.md.
#include "plant_node.hpp"

#include <fmt/core.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "grapple/participant/convert.hpp"
#include "grapple/participant/discovery.hpp"
#include "grapple/participant/heartbeat.hpp"
#include "grapple/mission_log/state_digest.hpp"
#include "grapple/participant/acks.hpp"
#include "grapple/participant/one_writer.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::plant_node {
namespace {

std::shared_ptr<spdlog::logger> logger() {
  auto l = spdlog::get("grapple-plant");
  if (!l) l = spdlog::stderr_color_mt("grapple-plant");
  return l;
}

}  // namespace

namespace {

using Clock = std::chrono::steady_clock;

// The plant's loop: one object per run (run() below). Publishes the state of step k, gets the
// command of step k (lockstep) or the newest one (real time, zero-order hold, watchdog),
// applies it, steps the plant one control period and publishes what happened.
class Loop : Outputs {
 public:
  explicit Loop(const NodeOptions& o);
  RunSummary run();

 private:
  // Outputs: the core's event samples, to the bus.
  void contact(const msg::ContactEvent& e) override { contact_w_->write(e); }
  void trace(const msg::ContactTrace& t) override { trace_w_->write(t); }
  void capture(const msg::CaptureEvent& e) override { capture_w_->write(e); }
  void status(const msg::MissionStatus& s) override { status_w_->write(s); }

  void waitForPeers();
  bool stopRequested() const { return o_.stop != nullptr && o_.stop->load(); }
  void writeState();
  bool fromTheController(const msg::ActuatorCommand& c);
  enum class Wait : std::uint8_t { kGot, kSafe, kStopped };
  Wait lockstepCommand(std::uint64_t k);
  void realtimeCommands(std::uint64_t k);

  const NodeOptions& o_;
  std::shared_ptr<spdlog::logger> log_;
  const scenario::Scenario sc_;
  const bool realtime_;
  const std::chrono::milliseconds wait_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Writer<msg::StepState>> step_w_;
  std::unique_ptr<bus::Writer<msg::StepState>> initial_w_;  // step 0's, once (transient-local)
  std::unique_ptr<bus::Writer<msg::Clock>> clock_w_;
  std::unique_ptr<bus::Writer<msg::RobotState>> robot_w_;
  std::unique_ptr<bus::Writer<msg::TargetState>> target_w_;
  std::unique_ptr<bus::Writer<msg::ContactEvent>> contact_w_;
  std::unique_ptr<bus::Writer<msg::ContactTrace>> trace_w_;
  std::unique_ptr<bus::Writer<msg::CaptureEvent>> capture_w_;
  std::unique_ptr<bus::Writer<msg::MissionStatus>> status_w_;
  std::unique_ptr<bus::Reader<msg::ActuatorCommand>> cmd_r_;
  std::unique_ptr<Core> core_;  // after the writers: it stamps with their stampers
  std::unique_ptr<participant::Heartbeat> heartbeat_;
  // Commands from the run's one controller only (RunSummary::foreign_commands).
  participant::OneWriter controller_writer_;

  RunSummary sum_;
  msg::ActuatorCommand cmd_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_cmd_wall_ = start_;
};

Loop::Loop(const NodeOptions& o)
    : o_(o),
      log_(logger()),
      sc_(scenario::loadScenario(o.scenario)),
      realtime_(o.realtime > 0),
      wait_(std::chrono::milliseconds(static_cast<long long>(o.wait_s * 1000))),
      controller_writer_(std::string(bus::kActuatorCommand.name), "actuator commands", "the plant", "controller",
                         o.strict_writers) {
  if (!(std::isfinite(o.wait_s) && o.wait_s > 0)) throw std::invalid_argument(fmt::format("--wait-s must be > 0, got {}", o.wait_s));
  const double end_time = o.end_time_s > 0 ? o.end_time_s : sc_.sim.end_time_s;  // checked by the core
  participant_ = bus::Participant::open(o.participantOptions("plant"));
  step_w_ = participant_->createWriter(bus::kStepState);
  initial_w_ = participant_->createWriter(bus::kInitialState);
  clock_w_ = participant_->createWriter(bus::kClock);
  robot_w_ = participant_->createWriter(bus::kRobotState);
  target_w_ = participant_->createWriter(bus::kTargetState);
  contact_w_ = participant_->createWriter(bus::kContactEvent);
  trace_w_ = participant_->createWriter(bus::kContactTrace);
  capture_w_ = participant_->createWriter(bus::kCaptureEvent);
  status_w_ = participant_->createWriter(bus::kMissionStatus);
  cmd_r_ = participant_->createReader(bus::kActuatorCommand);
  heartbeat_ = std::make_unique<participant::Heartbeat>(*participant_, "plant");
  core_ = std::make_unique<Core>(sc_, end_time, o.realtime,
                                 Stampers{.clock = &clock_w_->stamper(), .robot = &robot_w_->stamper(),
                                          .target = &target_w_->stamper(), .step = &step_w_->stamper(),
                                          .contact = &contact_w_->stamper(), .trace = &trace_w_->stamper(),
                                          .capture = &capture_w_->stamper(), .status = &status_w_->stamper()},
                                 static_cast<Outputs&>(*this), log_);
}

void Loop::waitForPeers() {
  // Discovery waits in slices, so that a stop signal is honoured while waiting.
  const auto waitMatched = [&](auto& endpoint, int count) {
    return participant::waitForMatchUnlessStopped(endpoint, count, wait_, o_.stop);
  };
  if (!waitMatched(*cmd_r_, 1)) {
    if (stopRequested()) throw std::runtime_error("stopped by a signal before the run started");
    // Lockstep cannot step without a controller; real time runs on and its watchdog goes SAFE.
    if (!realtime_) {
      throw std::runtime_error(fmt::format("no writer of grapple/actuator_command appeared within --wait-s {} s ({})",
                                           o_.wait_s, cmd_r_->describe()));
    }
    log_->warn("no writer of grapple/actuator_command within {} s; running in real time, the watchdog will put the "
               "plant in SAFE", o_.wait_s);
  }
  // The state is volatile: a reader that matches after step k never sees it (the logger would
  // miss the start). Wait for the readers the launcher expects (--readers): readers of the
  // state, on grapple/step_state (the mission's participants) or grapple/robot_state (anyone
  // else's controller, mission.md's topics). Default 1: the controller.
  const int readers = std::max(1, o_.state_readers);
  const auto stateReaders = [&] { return step_w_->matchedReaders() + robot_w_->matchedReaders(); };
  const auto deadline = Clock::now() + wait_;
  while (stateReaders() < readers && Clock::now() < deadline && !stopRequested())
    step_w_->waitForMatch(step_w_->matchedReaders() + 1, std::chrono::milliseconds(20));  // discovery, in slices
  if (stateReaders() < readers) {
    log_->warn("fewer than {} reader(s) of the state within {} s ({}, {}); running anyway", readers, o_.wait_s,
               step_w_->describe(), robot_w_->describe());
  }
  if (o_.clock_readers > 0 && !waitMatched(*clock_w_, o_.clock_readers)) {
    log_->warn("fewer than {} reader(s) of grapple/clock within {} s ({}); running anyway", o_.clock_readers, o_.wait_s,
               clock_w_->describe());
  }
  if (o_.event_readers > 0 && !waitMatched(*contact_w_, o_.event_readers)) {
    log_->warn("fewer than {} reader(s) of grapple/contact_event within {} s ({}); running anyway", o_.event_readers,
               o_.wait_s, contact_w_->describe());
  }
  if (o_.trace_readers > 0 && !waitMatched(*trace_w_, o_.trace_readers)) {
    log_->warn("fewer than {} reader(s) of grapple/contact_trace within {} s ({}); running anyway", o_.trace_readers,
               o_.wait_s, trace_w_->describe());
  }
}

// The step sample first (the controller waits on it); the contract topics only when someone
// reads them: volatile samples nobody has matched are not kept, so skipping them changes
// nothing on the wire and saves their serialization. Called again as it is (same seq) to re-send
// the state waited on: a re-send is not a new state, and equal runs must keep equal headers whatever
// discovery did.
void Loop::writeState() {
  const msg::StepState& s = core_->lastState();
  step_w_->write(s);
  if (clock_w_->matchedReaders() > 0) clock_w_->write(s.step_clock);
  if (robot_w_->matchedReaders() > 0) robot_w_->write(s.robot);
  if (target_w_->matchedReaders() > 0) target_w_->write(s.target);
}

bool Loop::fromTheController(const msg::ActuatorCommand& c) {
  const bool ours = controller_writer_.accept(*participant_, *cmd_r_, c.header.writer_id,
                                              [&](bool error, const std::string& line) {
                                                if (error) log_->error("{}", line);
                                                else log_->warn("{}", line);
                                              });
  sum_.foreign_commands = controller_writer_.refused();
  return ours;
}

// Lockstep: the command of step k; stale ones (earlier steps) are discarded. Commands that stop
// (a controller that died or hangs) put the plant in SAFE, as the real-time watchdog does, and
// the run goes on to its end without commands; the summary says so.
Loop::Wait Loop::lockstepCommand(std::uint64_t k) {
  const auto deadline = Clock::now() + wait_;
  auto resend = Clock::now() + std::chrono::milliseconds(500);
  while (!stopRequested()) {
    heartbeat_->beat();
    const auto now = Clock::now();
    if (now >= deadline) {
      core_->enterSafe(k, fmt::format("lockstep: no actuator command for step {} (t = {} s) within --wait-s {} s", k,
                                      core_->plant().time_s(), o_.wait_s));  // logs "SAFE: <why>"
      return Wait::kSafe;
    }
    // The state waited on, again every 500 ms: a reader may have matched after the first write
    // (step 0), or the controller died and a restarted one has just joined (volatile states:
    // it never saw the first write). Readers dedupe by step (a re-send has the same seq).
    if (now >= resend) {
      writeState();
      resend = now + std::chrono::milliseconds(500);
    }
    if (!cmd_r_->take(cmd_, std::min<Clock::duration>(deadline - now, std::chrono::milliseconds(50)))) continue;
    if (!fromTheController(cmd_)) continue;
    if (cmd_.header.step < k) continue;  // stale
    if (cmd_.header.step > k) {
      log_->warn("discarded actuator command for future step {} (plant at step {})", cmd_.header.step, k);
      continue;
    }
    core_->apply(cmd_, k);
    return Wait::kGot;
  }
  return Wait::kStopped;
}

// Real time: the command of step k if it comes within this step's wall-clock slot (a controller
// that keeps up then acts without a one-step delay; the slot's last quarter is left for the step
// itself), else the newest one held (zero-order hold); the watchdog puts the plant in SAFE when
// commands stop.
void Loop::realtimeCommands(std::uint64_t k) {
  const auto slot_end = start_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                     (static_cast<double>(k) + 0.75) * core_->period_s() / o_.realtime));
  bool have_k = false;
  auto take = [&](std::chrono::nanoseconds timeout) {
    if (!cmd_r_->take(cmd_, timeout)) return false;
    if (!fromTheController(cmd_)) return true;
    if (core_->apply(cmd_, k)) {
      last_cmd_wall_ = Clock::now();
      have_k = have_k || cmd_.header.step >= k;
    }
    return true;
  };
  while (take(std::chrono::nanoseconds(0))) {
  }
  while (!have_k && !stopRequested()) {
    heartbeat_->beat();
    const auto now = Clock::now();
    if (now >= slot_end) break;
    take(std::chrono::duration_cast<std::chrono::nanoseconds>(std::min<Clock::duration>(slot_end - now, std::chrono::milliseconds(50))));
  }
  const double age = std::chrono::duration<double>(Clock::now() - last_cmd_wall_).count();
  if (!core_->safe() && age > sc_.sim.watchdog_s) {
    core_->enterSafe(k, fmt::format("watchdog: last valid actuator command is {:.3f} s old (sim.watchdog_s {} s)", age,
                             sc_.sim.watchdog_s));
  }
}

RunSummary Loop::run() {
  waitForPeers();
  start_ = last_cmd_wall_ = Clock::now();
  std::uint64_t k = 0;
  participant::StepProfile& prof = sum_.profile;
  for (;; ++k) {
    prof.start();
    core_->state(k, std::chrono::duration<double>(Clock::now() - start_).count());
    heartbeat_->step(k, core_->plant().time_s());
    heartbeat_->beat();
    writeState();
    if (k == 0) initial_w_->write(core_->lastState());  // the same sample, kept for late joiners
    prof.lap(prof.publish_s);
    if (const std::string why = core_->endsHere(); !why.empty()) {
      sum_.ended_by = why;
      break;
    }
    if (stopRequested()) {
      sum_.ended_by = "signal";
      break;
    }
    if (!realtime_ && core_->safe()) {
      // Lockstep in SAFE (the commands stopped): zero actuation for the rest of the run, no
      // waiting; whatever still arrives is taken and dropped.
      while (cmd_r_->take(cmd_, std::chrono::nanoseconds(0))) {
      }
    } else if (!realtime_) {
      if (lockstepCommand(k) == Wait::kStopped) {  // stopped while waiting: step k's state is the last one
        sum_.ended_by = "signal";
        break;
      }
    } else {
      realtimeCommands(k);
    }
    const double waited_before = prof.wait_s;
    prof.lap(prof.wait_s);
    if (k == 0) prof.first_wait_s = prof.wait_s - waited_before;
    core_->advance(k);  // SAFE and a throw on a numerical fault
    prof.lap(prof.compute_s);
    ++prof.steps;
    if (realtime_) {
      std::this_thread::sleep_until(start_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                                 static_cast<double>(k + 1) * core_->period_s() / o_.realtime)));
      prof.lap(prof.wait_s);
    }
  }
  sum_.steps = k + 1;
  sum_.sim_time_s = core_->plant().time_s();
  sum_.digest = core_->digest();
  sum_.rejected_commands = core_->rejectedCommands();
  sum_.safe = core_->safe();
  participant::waitForAcknowledgments(stopRequested(), *step_w_, *initial_w_, *robot_w_, *target_w_, *clock_w_, *contact_w_, *trace_w_,
                                      *capture_w_, *status_w_);
  return sum_;
}

}  // namespace

RunSummary run(const NodeOptions& o) {
  Loop loop(o);
  return loop.run();
}

}  // namespace grapple::plant_node

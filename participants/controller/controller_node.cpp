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
#include <map>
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
RunSummary run(const NodeOptions& o, const std::atomic<bool>& stop) {
  const scenario::Scenario sc = scenario::loadScenario(o.scenario);
  if (!(std::isfinite(o.wait_s) && o.wait_s > 0))
    throw std::invalid_argument(fmt::format("--wait-s must be > 0, got {}", o.wait_s));
  const bool realtime = o.realtime > 0;
  mission::Controller ctl(sc, {.realtime = realtime, .end_after_terminal_s = o.end_after_terminal_s});
  const model::Model& robot = *sc.robot.model;
  const int nj = robot.nj();
  const int status_every = std::max(1, static_cast<int>(std::lround(sc.control.rate_hz)));  // 1 Hz sim

  auto participant = bus::Participant::open({.vendor = o.vendor, .domain = o.domain, .run_id = o.run_id, .name = "controller", .net = o.net, .starts = {}});
  auto step_r = participant->createReader(bus::kStepState);  // robot + target state of a step, one sample
  auto contact_r = participant->createReader(bus::kContactEvent);
  auto capture_r = participant->createReader(bus::kCaptureEvent);
  auto cplan_r = participant->createReader(bus::kCapturePlan);
  auto dplan_r = participant->createReader(bus::kDetumblePlan);
  auto cmd_w = participant->createWriter(bus::kActuatorCommand);
  auto status_w = participant->createWriter(bus::kMissionStatus);
  const auto wait = std::chrono::milliseconds(static_cast<long long>(o.wait_s * 1000));
  // Discovery waits in 100 ms slices, so that a stop signal (the launcher tearing a failed start
  // down) is honoured at once rather than after --wait-s.
  const auto matched = [&](auto& endpoint, int count) {
    if (participant::waitForMatchUnlessStopped(endpoint, count, wait, &stop)) return true;
    if (stop) throw std::runtime_error("stopped by a signal before the run started");
    return false;
  };
  if (!matched(*step_r, 1))
    throw std::runtime_error(fmt::format("no writer of grapple/step_state (the plant) within --wait-s {} s ({})",
                                         o.wait_s, step_r->describe()));
  if (!matched(*cmd_w, 1))
    throw std::runtime_error(fmt::format("no reader of grapple/actuator_command (the plant) within --wait-s {} s ({})",
                                         o.wait_s, cmd_w->describe()));
  if (o.command_readers > 1 && !matched(*cmd_w, o.command_readers))
    std::fprintf(stderr, "grapple-controller: warning: fewer than %d readers of grapple/actuator_command within %g s (%s)\n",
                 o.command_readers, o.wait_s, cmd_w->describe().c_str());
  if (o.status_readers > 0 && !matched(*status_w, o.status_readers))
    std::fprintf(stderr, "grapple-controller: warning: fewer than %d readers of grapple/mission_status within %g s (%s)\n",
                 o.status_readers, o.wait_s, status_w->describe().c_str());

  RunSummary sum;
  std::map<std::uint64_t, msg::StepState> steps;  // the plant's states, by step
  std::map<std::uint32_t, msg::CaptureEvent> captures;
  std::map<std::uint32_t, msg::DetumblePlan> dplans;
  std::optional<msg::ActuatorCommand> last_cmd;
  std::optional<msg::Phase> published;
  std::uint64_t seq_cmd = 0, seq_status = 0, k = 0;
  double cur_time = 0.0, last_w_T = 0.0, last_w_B = 0.0;
  bool answered_any = false;
  msg::StepState ss;
  msg::ContactEvent ce;
  msg::CaptureEvent cap;
  msg::CapturePlan cp;
  msg::DetumblePlan dp;
  msg::ActuatorCommand cmd;

  auto publishStatus = [&](std::uint64_t step, double t) {
    msg::MissionStatus st;
    st.header.step = step;
    st.header.sim_time_s = t;
    st.header.writer_id = "controller";
    st.header.seq = seq_status++;
    st.phase = ctl.phase();
    st.reason = ctl.reason();
    st.target_rate_rad_s = last_w_T;
    st.base_rate_rad_s = last_w_B;
    status_w->write(st);
    if (!published || *published != ctl.phase()) {
      std::fprintf(ctl.phase() == msg::Phase::kAborted ? stderr : stdout, "grapple-controller: %s at step %llu (t = %.3f s): %s\n",
                   phaseName(ctl.phase()), static_cast<unsigned long long>(step), t, ctl.reason().c_str());
      if (ctl.terminal()) std::printf("grapple-controller: summary %s\n", ctl.summary().dump().c_str());
      std::fflush(stdout);
      std::fflush(stderr);
    }
    published = ctl.phase();
  };
  auto syncStatus = [&](std::uint64_t step, double t) {
    if (!published || *published != ctl.phase()) publishStatus(step, t);
  };
  auto acceptCapturePlan = [&](const msg::CapturePlan& p) {
    switch (ctl.offerCapturePlan(participant::capturePlanFromMsg(p))) {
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
  };
  auto storeCapture = [&](const msg::CaptureEvent& e) { captures.emplace(e.capture_id, e); };
  auto storeDetumblePlan = [&](const msg::DetumblePlan& p) { dplans.emplace(p.capture_id, p); };
  auto handleContact = [&](const msg::ContactEvent& e) {
    ctl.onContact(participant::contactFromMsg(e));
    syncStatus(e.header.step, e.header.sim_time_s);
  };
  // States, by step. Lockstep: a re-sent state of the step already answered gets the same
  // command again (the plant re-sends step 0 until a command arrives).
  auto storeStep = [&](const msg::StepState& m) {
    if (!realtime && m.header.step < k) {
      if (last_cmd && m.header.step == last_cmd->header.step) cmd_w->write(*last_cmd);
      return;
    }
    if (realtime && answered_any && m.header.step < k) return;
    steps[m.header.step] = m;
  };
  const auto no_wait = std::chrono::nanoseconds(0);
  // Every input from its run's one participant of that role; another writer's samples are
  // refused (RunSummary::foreign_samples), each stranger reported once.
  const bool strict = o.strict_writers;
  participant::OneWriter from_plant_states(std::string(bus::kStepState.name), "states", "the controller", "plant", strict),
      from_plant_contacts(std::string(bus::kContactEvent.name), "contact events", "the controller", "plant", strict),
      from_plant_captures(std::string(bus::kCaptureEvent.name), "capture events", "the controller", "plant", strict),
      from_capture_planner(std::string(bus::kCapturePlan.name), "capture plans", "the controller", "capture-planner",
                           strict),
      from_detumbler(std::string(bus::kDetumblePlan.name), "detumble plans", "the controller", "detumbler", strict);
  const auto report = participant::stderrReport("grapple-controller");
  // Takes every sample a reader holds, handing each of its run's writer (`guard`) to `handle`.
  auto drain = [&](auto& reader, participant::OneWriter& guard, auto& sample, const auto& handle) {
    while (reader->take(sample, no_wait)) {
      if (!guard.accept(*participant, *reader, sample.header.writer_id, report)) {
        ++sum.foreign_samples;
        continue;
      }
      handle(sample);
    }
  };
  auto drainInputs = [&] {  // events and plans
    drain(contact_r, from_plant_contacts, ce, handleContact);
    drain(capture_r, from_plant_captures, cap, storeCapture);
    drain(cplan_r, from_capture_planner, cp, acceptCapturePlan);
    drain(dplan_r, from_detumbler, dp, storeDetumblePlan);
  };
  // Every input on one wait-set (the vendor's own wait primitive: a sample on any reader wakes
  // it at once; never a sleep or a timed poll). waitFor blocks until ready() holds, taking and
  // handling whatever arrives on any input meanwhile; the wall deadline is the limit (wait_s),
  // the stop flag is looked at every 100 ms (a deadline for Ctrl-C, not a poll for data).
  auto ws = participant->createWaitSet();
  const int in_step = ws->attach(*step_r), in_contact = ws->attach(*contact_r),
            in_capture = ws->attach(*capture_r), in_cplan = ws->attach(*cplan_r), in_dplan = ws->attach(*dplan_r);
  auto takeReady = [&](const bus::ReadySet& ready) {
    if (ready.contains(in_step)) drain(step_r, from_plant_states, ss, storeStep);
    if (ready.contains(in_contact)) drain(contact_r, from_plant_contacts, ce, handleContact);
    if (ready.contains(in_capture)) drain(capture_r, from_plant_captures, cap, storeCapture);
    if (ready.contains(in_cplan)) drain(cplan_r, from_capture_planner, cp, acceptCapturePlan);
    if (ready.contains(in_dplan)) drain(dplan_r, from_detumbler, dp, storeDetumblePlan);
  };
  auto waitFor = [&](const auto& ready, Clock::duration limit) {
    const auto deadline = Clock::now() + limit;
    while (!ready() && !stop) {
      const auto now = Clock::now();
      if (now >= deadline) break;
      takeReady(ws->waitUntil(std::min<Clock::time_point>(deadline, now + std::chrono::milliseconds(100))));
    }
    return ready();
  };
  // Real time: an event that belongs to a state already here (the capture event of a latched
  // state) is waited for at most one control period.
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / sc.control.rate_hz));

  participant::StepProfile& prof = sum.profile;
  while (!stop) {
    prof.start();
    drain(step_r, from_plant_states, ss, storeStep);
    // The step to answer. Lockstep: step k (waiting on every input at once).
    // Real time: the newest state not older than k.
    std::optional<std::uint64_t> step;
    if (!realtime) {
      if (waitFor([&] { return steps.count(k) > 0; }, wait)) step = k;
    } else if (waitFor([&] { return !steps.empty(); }, wait)) {
      drain(step_r, from_plant_states, ss, storeStep);
      step = steps.rbegin()->first;
    }
    if (stop) break;
    drainInputs();  // events and plans that came with (or before) this step's states
    if (!step) {
      if (!answered_any)
        throw std::runtime_error(fmt::format("no step_state of step {} within --wait-s {} s ({})", k,
                                             o.wait_s, step_r->describe()));
      std::printf("grapple-controller: no state for %.3g s after step %llu: the plant has stopped\n", o.wait_s,
                  static_cast<unsigned long long>(k - 1));
      break;
    }
    const msg::RobotState& r = steps[*step].robot;
    const msg::TargetState& tg = steps[*step].target;
    cur_time = r.header.sim_time_s;
    last_w_T = std::hypot(tg.twist_I.angular_rad_s[0], tg.twist_I.angular_rad_s[1], tg.twist_I.angular_rad_s[2]);
    last_w_B = std::hypot(r.base_twist_I.angular_rad_s[0], r.base_twist_I.angular_rad_s[1], r.base_twist_I.angular_rad_s[2]);
    // Inputs this step needs (lockstep blocks on them; real time uses what has come).
    std::string bad = checkRobotState(r, nj);
    if (bad.empty()) bad = checkTargetState(tg);
    if (!bad.empty()) ctl.abort(bad, true);
    if (!ctl.terminal() && !ctl.hasCapturePlan() && !realtime) {
      if (!waitFor([&] { return ctl.hasCapturePlan() || ctl.terminal(); }, wait) &&
          !ctl.terminal() && !stop)
        ctl.abort(fmt::format("no capture plan within --wait-s {} s", o.wait_s));
    }
    if (!ctl.terminal() && tg.latched && !ctl.hasCapture()) {
      // A latch follows a touch: its contact event first, so the phases come in order
      // (touch and latch can fall into one control step; events and states are other writers).
      if (!realtime) waitFor([&] { return !ctl.waitsForContact(); }, wait);
      auto have = [&] { return !captures.empty(); };
      if (realtime) waitFor(have, period);
      if (!realtime && !waitFor(have, wait) && !stop)
        ctl.abort(fmt::format("target latched at step {} but no capture event within --wait-s {} s", *step, o.wait_s));
      if (have()) {
        const msg::CaptureEvent& e = captures.begin()->second;
        std::string why = checkRobotState(e.robot, nj);
        if (why.empty()) why = checkTargetState(e.target);
        if (!why.empty()) ctl.abort(fmt::format("capture event {}: {}", e.capture_id, why), true);
        else ctl.onCapture(participant::captureFromMsg(robot, sc.robot.endEffector(), e));
      }
      syncStatus(*step, cur_time);
    }
    if (!ctl.terminal() && ctl.hasCapture() && !ctl.hasDetumblePlan()) {
      auto have = [&] { return dplans.count(ctl.captureId()) > 0; };
      if (!realtime && !waitFor(have, wait) && !stop)
        ctl.abort(fmt::format("no detumble plan for capture {} within --wait-s {} s", ctl.captureId(), o.wait_s));
      if (have()) {
        const msg::DetumblePlan& p = dplans[ctl.captureId()];
        const std::string why = p.rejected_reason.empty() ? checkDetumblePlan(p) : std::string();
        if (!why.empty()) ctl.abort(why);
        else ctl.setDetumblePlan(participant::detumblePlanFromMsg(p));
      }
    }
    if (stop) break;
    prof.lap(prof.wait_s);
    syncStatus(*step, cur_time);
    const mission::Command& answer =
        bad.empty() ? ctl.step(participant::robotSampleFromMsg(robot, r), participant::targetSampleFromMsg(tg))
                    : ctl.stepUnusable(*step, cur_time, bad);
    participant::commandToMsg(answer, cmd);
    const bool end_run = ctl.ended();
    cmd.header.writer_id = "controller";
    cmd.header.seq = seq_cmd++;
    prof.lap(prof.compute_s);
    cmd_w->write(cmd);
    last_cmd = cmd;
    answered_any = true;
    if (!published || *published != ctl.phase() || *step % static_cast<std::uint64_t>(status_every) == 0)
      publishStatus(*step, cur_time);
    prof.lap(prof.publish_s);
    ++prof.steps;
    k = *step + 1;
    steps.erase(steps.begin(), steps.upper_bound(*step));
    if (end_run) {
      std::printf("grapple-controller: ended the run at step %llu (t = %.3f s)\n",
                  static_cast<unsigned long long>(*step), cur_time);
      break;
    }
  }
  if (answered_any) publishStatus(k - 1, cur_time);
  sum.phase = ctl.phase();
  sum.reason = ctl.reason();
  sum.mission = ctl.summary();
  participant::waitForAcknowledgments(stop.load(), *cmd_w, *status_w);
  return sum;
}

}  // namespace grapple::controller_node

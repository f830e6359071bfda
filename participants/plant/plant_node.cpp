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
#include "grapple/mission_log/state_digest.hpp"
#include "grapple/participant/acks.hpp"
#include "grapple/participant/one_writer.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::plant_node {
namespace {

using participant::poseMsg;
using participant::vec3Msg;

std::shared_ptr<spdlog::logger> logger() {
  auto l = spdlog::get("grapple-plant");
  if (!l) l = spdlog::stderr_color_mt("grapple-plant");
  return l;
}

}  // namespace

void fillRobotState(plant::Plant& p, msg::RobotState& out) {
  const plant::RobotMeasurement& r = p.robot();
  const int nj = p.model().nj();
  Eigen::Isometry3d X_IB = Eigen::Isometry3d::Identity();
  X_IB.linear() = r.state.q_IB.normalized().toRotationMatrix();
  X_IB.translation() = r.state.p_B_I;
  out.base_pose_I = poseMsg(X_IB);
  out.base_twist_I.linear_m_s = vec3Msg(r.state.v_B_I);
  out.base_twist_I.angular_rad_s = vec3Msg(r.state.w_B_I);
  out.q_rad.resize(static_cast<std::size_t>(nj));
  out.qd_rad_s.resize(static_cast<std::size_t>(nj));
  out.tau_applied_Nm.resize(static_cast<std::size_t>(nj));
  out.at_limit.resize(static_cast<std::size_t>(nj));
  for (int j = 0; j < nj; ++j) {
    const std::size_t k = static_cast<std::size_t>(j);
    out.q_rad[k] = r.state.theta_rad[j];
    out.qd_rad_s[k] = r.state.theta_dot_rad_s[j];
    out.tau_applied_Nm[k] = r.tau_applied_Nm[j];
    out.at_limit[k] = r.at_limit[k];
  }
  out.ee_pose_I = poseMsg(r.X_IE);
  out.ee_twist_I.linear_m_s = vec3Msg(r.V_E.head<3>());
  out.ee_twist_I.angular_rad_s = vec3Msg(r.V_E.tail<3>());
  out.system_com_I_m = vec3Msg(r.com_I);
  out.linear_momentum_I_Ns = vec3Msg(r.P_I);
  out.angular_momentum_I_Nms = vec3Msg(r.L_I);
}

void fillTargetState(plant::Plant& p, msg::TargetState& out) {
  const plant::TargetMeasurement& t = p.target();
  out.pose_I = poseMsg(t.X_IT);
  out.twist_I.linear_m_s = vec3Msg(t.v_T_I);
  out.twist_I.angular_rad_s = vec3Msg(t.w_T_I);
  out.grasp_pose_I = poseMsg(t.X_IG);
  out.grasp_twist_I.linear_m_s = vec3Msg(t.v_G_I);
  out.grasp_twist_I.angular_rad_s = vec3Msg(t.w_T_I);
  out.euler_torque_T_Nm = vec3Msg(t.euler_torque_T_Nm);
  out.latched = p.latched();
}

void fillContactEvent(const plant::ContactEpisode& e, const plant::ContactSample& c, bool in_contact,
                      msg::ContactEvent& out) {
  out.contact_id = e.id;
  out.in_contact = in_contact;
  out.penetration_m = in_contact ? c.penetration_m : 0.0;
  out.penetration_rate_m_s = c.rate_m_s;
  out.normal_I = vec3Msg(c.normal_I);
  out.point_I_m = vec3Msg(c.point_I);
  out.force_N = in_contact ? c.force_n : 0.0;
  out.peak_force_N = e.peak_force_n;
  out.impulse_N_s = e.impulse_n_s;
  out.onset_velocity_m_s = e.onset_velocity_m_s;
  out.duration_s = e.duration_s;
}

void fillContactTrace(const plant::ContactEpisode& e, const plant::ContactTrace* t, msg::ContactTrace& out) {
  out.contact_id = e.id;
  out.start_time_s = e.start_time_s;
  out.end_time_s = e.end_time_s;
  out.onset_velocity_m_s = e.onset_velocity_m_s;
  out.lambda = e.lambda;
  out.ended_by_latch = e.ended_by_latch;
  if (t == nullptr || t->episode_id != e.id) {
    out.truncated = true;
    out.t_s.clear();
    out.penetration_m.clear();
    out.penetration_rate_m_s.clear();
    out.force_N.clear();
    return;
  }
  out.truncated = t->truncated();
  out.t_s = t->t_s;
  out.penetration_m = t->penetration_m;
  out.penetration_rate_m_s = t->rate_m_s;
  out.force_N = t->force_n;
}

void fillCaptureEvent(const plant::CaptureRecord& c, const plant::Plant& p, msg::CaptureEvent& out) {
  const plant::RobotMeasurement& r = c.robot;
  out.capture_id = 1;
  out.capture_time_s = c.time_s;
  Eigen::Isometry3d X_IB = Eigen::Isometry3d::Identity();
  X_IB.linear() = r.state.q_IB.normalized().toRotationMatrix();
  X_IB.translation() = r.state.p_B_I;
  msg::RobotState& rs = out.robot;
  rs.header.sim_time_s = c.time_s;
  rs.base_pose_I = poseMsg(X_IB);
  rs.base_twist_I.linear_m_s = vec3Msg(r.state.v_B_I);
  rs.base_twist_I.angular_rad_s = vec3Msg(r.state.w_B_I);
  const int nj = p.model().nj();
  rs.q_rad.assign(r.state.theta_rad.data(), r.state.theta_rad.data() + nj);
  rs.qd_rad_s.assign(r.state.theta_dot_rad_s.data(), r.state.theta_dot_rad_s.data() + nj);
  rs.tau_applied_Nm.assign(r.tau_applied_Nm.data(), r.tau_applied_Nm.data() + nj);
  rs.at_limit = r.at_limit;
  rs.ee_pose_I = poseMsg(r.X_IE);
  rs.ee_twist_I.linear_m_s = vec3Msg(r.V_E.head<3>());
  rs.ee_twist_I.angular_rad_s = vec3Msg(r.V_E.tail<3>());
  rs.system_com_I_m = vec3Msg(r.com_I);
  rs.linear_momentum_I_Ns = vec3Msg(r.P_I);
  rs.angular_momentum_I_Nms = vec3Msg(r.L_I);
  msg::TargetState& ts = out.target;
  ts.header.sim_time_s = c.time_s;
  ts.pose_I = poseMsg(c.target.X_IT);
  ts.twist_I.linear_m_s = vec3Msg(c.target.v_T_I);
  ts.twist_I.angular_rad_s = vec3Msg(c.target.w_T_I);
  ts.grasp_pose_I = poseMsg(c.target.X_IG);
  ts.grasp_twist_I.linear_m_s = vec3Msg(c.target.v_G_I);
  ts.grasp_twist_I.angular_rad_s = vec3Msg(c.target.w_T_I);
  ts.euler_torque_T_Nm = vec3Msg(c.target.euler_torque_T_Nm);
  ts.latched = true;
  out.grasp_in_ee = poseMsg(c.X_EG);
}

std::string toActuation(const msg::ActuatorCommand& cmd, int nj, plant::Actuation& out) {
  const auto mode = static_cast<unsigned>(cmd.mode);
  if (mode > static_cast<unsigned>(msg::CommandMode::kEnd)) {
    return fmt::format("unknown mode {} (valid: 0 torque, 1 zero, 2 safe, 3 end)", mode);
  }
  if (static_cast<int>(cmd.joint_torque_Nm.size()) != nj) {
    return fmt::format("joint_torque_Nm has {} values, the robot has {} joints", cmd.joint_torque_Nm.size(), nj);
  }
  plant::Actuation a;
  a.base_force_I_N = Eigen::Vector3d(cmd.base_force_I_N[0], cmd.base_force_I_N[1], cmd.base_force_I_N[2]);
  a.base_torque_I_Nm = Eigen::Vector3d(cmd.base_torque_I_Nm[0], cmd.base_torque_I_Nm[1], cmd.base_torque_I_Nm[2]);
  a.joint_torque_Nm = Eigen::Map<const Eigen::VectorXd>(cmd.joint_torque_Nm.data(), nj);
  // Checked whatever the mode: a NaN is a fault of the sender even in a zero command.
  const std::string why = plant::checkActuation(a, nj);
  if (!why.empty()) return why;
  if (cmd.mode != msg::CommandMode::kTorque && cmd.mode != msg::CommandMode::kEnd) {
    a.base_force_I_N.setZero();
    a.base_torque_I_Nm.setZero();
    a.joint_torque_Nm.setZero();
  }
  out = a;
  return "";
}

namespace {

using Clock = std::chrono::steady_clock;

// The plant's loop: one object per run (run() below). Publishes the state of step k, gets the
// command of step k (lockstep) or the newest one (real time, zero-order hold, watchdog),
// applies it, steps the plant one control period and publishes what happened.
class Loop {
 public:
  explicit Loop(const NodeOptions& o);
  RunSummary run();

 private:
  void waitForPeers();
  bool stopRequested() const { return o_.stop != nullptr && o_.stop->load(); }
  void enterSafe(std::uint64_t step, const std::string& reason);
  void writeState();
  void publishState(std::uint64_t k);
  void publishEvents(std::uint64_t k);
  void publishCapture(std::uint64_t k);
  bool fromTheController(const msg::ActuatorCommand& c);
  bool applyCommand(const msg::ActuatorCommand& c, std::uint64_t k);
  enum class Wait : std::uint8_t { kGot, kSafe, kStopped };
  Wait lockstepCommand(std::uint64_t k);
  void realtimeCommands(std::uint64_t k);
  void reportJointLimits();

  const NodeOptions& o_;
  std::shared_ptr<spdlog::logger> log_;
  const scenario::Scenario sc_;
  plant::Plant plant_;
  const int nj_;
  const double period_;
  const double end_time_;
  const bool realtime_;
  const std::chrono::milliseconds wait_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Writer<msg::StepState>> step_w_;
  std::unique_ptr<bus::Writer<msg::Clock>> clock_w_;
  std::unique_ptr<bus::Writer<msg::RobotState>> robot_w_;
  std::unique_ptr<bus::Writer<msg::TargetState>> target_w_;
  std::unique_ptr<bus::Writer<msg::ContactEvent>> contact_w_;
  std::unique_ptr<bus::Writer<msg::ContactTrace>> trace_w_;
  std::unique_ptr<bus::Writer<msg::CaptureEvent>> capture_w_;
  std::unique_ptr<bus::Writer<msg::MissionStatus>> status_w_;
  std::unique_ptr<bus::Reader<msg::ActuatorCommand>> cmd_r_;
  // Commands from the run's one controller only (RunSummary::foreign_commands).
  participant::OneWriter controller_writer_;

  RunSummary sum_;
  mission_log::StateDigest digest_;  // state_digest (mission_log/state_digest.hpp)
  // One sample per step for the mission's participants (grapple/step_state); its parts are the
  // samples of the three contract topics, written there too for whoever reads them.
  msg::StepState step_sample_;
  msg::ContactTrace trace_;
  msg::ActuatorCommand cmd_;
  plant::Actuation act_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_cmd_wall_ = start_;
  bool safe_ = false;
  bool end_requested_ = false;      // a kEnd command was applied
  std::size_t episodes_seen_ = 0;   // episodes whose touch event was published
  std::size_t episodes_closed_ = 0;
  bool capture_sent_ = false;
  std::uint64_t limit_hits_ = 0;
};

Loop::Loop(const NodeOptions& o)
    : o_(o),
      log_(logger()),
      sc_(scenario::loadScenario(o.scenario)),
      plant_(sc_),
      nj_(plant_.model().nj()),
      period_(1.0 / sc_.control.rate_hz),
      end_time_(o.end_time_s > 0 ? o.end_time_s : sc_.sim.end_time_s),
      realtime_(o.realtime > 0),
      wait_(std::chrono::milliseconds(static_cast<long long>(o.wait_s * 1000))),
      controller_writer_(std::string(bus::kActuatorCommand.name), "actuator commands", "the plant", "controller",
                         o.strict_writers) {
  if (!(std::isfinite(o.wait_s) && o.wait_s > 0)) throw std::invalid_argument(fmt::format("--wait-s must be > 0, got {}", o.wait_s));
  if (!(std::isfinite(end_time_) && end_time_ >= 0))
    throw std::invalid_argument(fmt::format("--end-time must be >= 0, got {}", end_time_));
  participant_ = bus::Participant::open(o.participantOptions("plant"));
  step_w_ = participant_->createWriter(bus::kStepState);
  clock_w_ = participant_->createWriter(bus::kClock);
  robot_w_ = participant_->createWriter(bus::kRobotState);
  target_w_ = participant_->createWriter(bus::kTargetState);
  contact_w_ = participant_->createWriter(bus::kContactEvent);
  trace_w_ = participant_->createWriter(bus::kContactTrace);
  capture_w_ = participant_->createWriter(bus::kCaptureEvent);
  status_w_ = participant_->createWriter(bus::kMissionStatus);
  cmd_r_ = participant_->createReader(bus::kActuatorCommand);
  msg::Clock& clk = step_sample_.step_clock;
  clk.dt_s = period_;
  clk.mode = realtime_ ? msg::ClockMode::kRealtime : msg::ClockMode::kLockstep;
  clk.realtime_factor = realtime_ ? o.realtime : 0.0;
  act_.joint_torque_Nm = Eigen::VectorXd::Zero(nj_);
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

void Loop::enterSafe(std::uint64_t step, const std::string& reason) {
  if (safe_) return;
  safe_ = true;
  sum_.safe = true;
  act_.base_force_I_N.setZero();
  act_.base_torque_I_Nm.setZero();
  act_.joint_torque_Nm.setZero();
  plant_.zeroActuation();
  msg::MissionStatus st;
  status_w_->stamp(st.header, step, plant_.time_s());
  st.phase = msg::Phase::kSafe;
  st.reason = reason;
  st.target_rate_rad_s = plant_.target().w_T_I.norm();
  st.base_rate_rad_s = plant_.robot().state.w_B_I.norm();
  status_w_->write(st);
  log_->error("SAFE: {}", reason);
}

// The step sample first (the controller waits on it); the contract topics only when someone
// reads them: volatile samples nobody has matched are not kept, so skipping them changes
// nothing on the wire and saves their serialization. Called again as it is (same seq) to re-send
// step 0: a re-send is not a new state, and equal runs must keep equal headers whatever
// discovery did.
void Loop::writeState() {
  step_w_->write(step_sample_);
  if (clock_w_->matchedReaders() > 0) clock_w_->write(step_sample_.step_clock);
  if (robot_w_->matchedReaders() > 0) robot_w_->write(step_sample_.robot);
  if (target_w_->matchedReaders() > 0) target_w_->write(step_sample_.target);
}

void Loop::publishState(std::uint64_t k) {
  const double t = plant_.time_s();
  msg::Clock& clk = step_sample_.step_clock;
  msg::RobotState& rs = step_sample_.robot;
  msg::TargetState& ts = step_sample_.target;
  clock_w_->stamp(clk.header, k, t);
  clk.wall_time_s = std::chrono::duration<double>(Clock::now() - start_).count();
  fillRobotState(plant_, rs);
  robot_w_->stamp(rs.header, k, t);  // whether or not robot_w writes it (the step sample holds it)
  fillTargetState(plant_, ts);
  target_w_->stamp(ts.header, k, t);
  step_w_->stamp(step_sample_.header, k, t);
  digest_.add(rs);
  digest_.add(ts);
  writeState();
}

void Loop::publishEvents(std::uint64_t k) {
  const auto& eps = plant_.episodes();
  const plant::ContactSample c = plant_.contact();
  for (std::size_t i = episodes_closed_; i < eps.size(); ++i) {
    const plant::ContactEpisode& e = eps[i];
    msg::ContactEvent ev;
    if (i >= episodes_seen_) {  // touch
      fillContactEvent(e, c, true, ev);
      ev.force_N = e.peak_force_n > 0 && !e.active ? 0.0 : c.force_n;
      contact_w_->stamp(ev.header, k, e.start_time_s);
      contact_w_->write(ev);
      episodes_seen_ = i + 1;
      log_->info("contact {}: touch at t = {:.6f} s, v0 = {:.6g} m/s", e.id, e.start_time_s, e.onset_velocity_m_s);
      if (e.active) continue;
    }
    fillContactEvent(e, c, e.active, ev);
    contact_w_->stamp(ev.header, k, plant_.time_s());
    contact_w_->write(ev);  // periodic while in contact; final on separation / latch
    if (e.active) continue;
    episodes_closed_ = i + 1;
    // The episode's sub-step history, once, stamped with its end (docs/plant.md).
    const plant::ContactTrace* t = plant_.trace(e.id);
    fillContactTrace(e, t, trace_);
    trace_w_->stamp(trace_.header, k, e.end_time_s);
    trace_w_->write(trace_);
    if (trace_.truncated) {
      log_->warn("contact {}: trace truncated ({} of {} sub-steps kept)", e.id, trace_.force_N.size(),
                 t != nullptr ? t->substeps : 0);
    }
    log_->info("contact {}: {} at t = {:.6f} s, peak {:.6g} N, impulse {:.6g} N s, duration {:.6g} s", e.id,
               e.ended_by_latch ? "latched" : "separated", e.end_time_s, e.peak_force_n, e.impulse_n_s, e.duration_s);
  }
  publishCapture(k);
}

void Loop::publishCapture(std::uint64_t k) {
  if (capture_sent_ || !plant_.capture()) return;
  msg::CaptureEvent ce;
  fillCaptureEvent(*plant_.capture(), plant_, ce);
  capture_w_->stamp(ce.header, k, plant_.capture()->time_s);
  ce.robot.header = ce.header;
  ce.target.header = ce.header;
  capture_w_->write(ce);
  capture_sent_ = true;
  log_->info("capture at t = {:.6f} s", plant_.capture()->time_s);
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

bool Loop::applyCommand(const msg::ActuatorCommand& c, std::uint64_t k) {
  plant::Actuation a;
  const std::string why = toActuation(c, nj_, a);
  if (!why.empty()) {
    ++sum_.rejected_commands;
    log_->error("rejected actuator command for step {} from '{}': {}; not applied (previous command held)", c.header.step,
                c.header.writer_id, why);
    return false;
  }
  if (c.mode == msg::CommandMode::kSafe) {
    enterSafe(k, fmt::format("controller '{}' requested SAFE at step {}", c.header.writer_id, c.header.step));
    return true;
  }
  if (c.mode == msg::CommandMode::kEnd && !end_requested_) {
    end_requested_ = true;
    log_->info("controller '{}' ended the run at step {}", c.header.writer_id, c.header.step);
  }
  if (!safe_) {
    act_ = a;
    plant_.setActuation(act_);
  }
  return true;
}

// Lockstep: the command of step k; stale ones (earlier steps) are discarded. Commands that stop
// (a controller that died or hangs) put the plant in SAFE, as the real-time watchdog does, and
// the run goes on to its end without commands; the summary says so.
Loop::Wait Loop::lockstepCommand(std::uint64_t k) {
  const auto deadline = Clock::now() + wait_;
  auto resend = Clock::now() + std::chrono::milliseconds(500);
  while (!stopRequested()) {
    const auto now = Clock::now();
    if (now >= deadline) {
      enterSafe(k, fmt::format("lockstep: no actuator command for step {} (t = {} s) within --wait-s {} s", k,
                               plant_.time_s(), o_.wait_s));  // logs "SAFE: <why>"
      return Wait::kSafe;
    }
    if (k == 0 && now >= resend) {  // a reader may have matched after the first write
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
    applyCommand(cmd_, k);
    return Wait::kGot;
  }
  return Wait::kStopped;
}

// Real time: the command of step k if it comes within this step's wall-clock slot (a controller
// that keeps up then acts without a one-step delay; the slot's last quarter is left for the step
// itself), else the newest one held (zero-order hold); the watchdog puts the plant in SAFE when
// commands stop.
void Loop::realtimeCommands(std::uint64_t k) {
  const auto slot_end = start_ + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>((static_cast<double>(k) + 0.75) * period_ / o_.realtime));
  bool have_k = false;
  auto take = [&](std::chrono::nanoseconds timeout) {
    if (!cmd_r_->take(cmd_, timeout)) return false;
    if (!fromTheController(cmd_)) return true;
    if (applyCommand(cmd_, k)) {
      last_cmd_wall_ = Clock::now();
      have_k = have_k || cmd_.header.step >= k;
    }
    return true;
  };
  while (take(std::chrono::nanoseconds(0))) {
  }
  while (!have_k && !stopRequested()) {
    const auto now = Clock::now();
    if (now >= slot_end) break;
    take(std::chrono::duration_cast<std::chrono::nanoseconds>(std::min<Clock::duration>(slot_end - now, std::chrono::milliseconds(50))));
  }
  const double age = std::chrono::duration<double>(Clock::now() - last_cmd_wall_).count();
  if (!safe_ && age > sc_.sim.watchdog_s) {
    enterSafe(k, fmt::format("watchdog: last valid actuator command is {:.3f} s old (sim.watchdog_s {} s)", age,
                             sc_.sim.watchdog_s));
  }
}

void Loop::reportJointLimits() {  // reported when hit (the flags are in robot_state)
  if (plant_.jointLimitHits() == limit_hits_) return;
  limit_hits_ = plant_.jointLimitHits();
  const plant::RobotMeasurement& r = plant_.robot();
  std::string joints;
  for (int j = 0; j < nj_; ++j) {
    if (r.at_limit[static_cast<std::size_t>(j)]) joints += (joints.empty() ? "" : ", ") + plant_.model().jointNames()[static_cast<std::size_t>(j)];
  }
  log_->warn("joint limit reached at t = {:.3f} s: {}", plant_.time_s(), joints);
}

RunSummary Loop::run() {
  waitForPeers();
  start_ = last_cmd_wall_ = Clock::now();
  std::uint64_t k = 0;
  participant::StepProfile& prof = sum_.profile;
  for (;; ++k) {
    prof.start();
    publishState(k);
    prof.lap(prof.publish_s);
    if (end_requested_) {
      sum_.ended_by = "controller";
      break;
    }
    if (plant_.time_s() >= end_time_ - 1e-9) break;
    if (stopRequested()) {
      sum_.ended_by = "signal";
      break;
    }
    if (!realtime_ && safe_) {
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
    prof.lap(prof.wait_s);
    if (!plant_.step(period_)) {
      enterSafe(k, plant_.fault());
      throw std::runtime_error(plant_.fault());
    }
    publishEvents(k + 1);
    reportJointLimits();
    prof.lap(prof.compute_s);
    ++prof.steps;
    if (realtime_) {
      std::this_thread::sleep_until(start_ + std::chrono::duration_cast<Clock::duration>(
                                                 std::chrono::duration<double>(static_cast<double>(k + 1) * period_ / o_.realtime)));
      prof.lap(prof.wait_s);
    }
  }
  sum_.steps = k + 1;
  sum_.sim_time_s = plant_.time_s();
  sum_.digest = digest_.hex();
  participant::waitForAcknowledgments(stopRequested(), *step_w_, *robot_w_, *target_w_, *clock_w_, *contact_w_, *trace_w_,
                                      *capture_w_, *status_w_);
  return sum_;
}

}  // namespace

RunSummary run(const NodeOptions& o) {
  Loop loop(o);
  return loop.run();
}

}  // namespace grapple::plant_node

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

#include "grapple/participant/discovery.hpp"
#include "grapple/mission_log/state_digest.hpp"
#include "grapple/participant/acks.hpp"
#include "grapple/participant/one_writer.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::plant_node {
namespace {

msg::Vec3 v3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
msg::Quat quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(R).normalized();
  return {q.w(), q.x(), q.y(), q.z()};
}
msg::Pose pose(const Eigen::Isometry3d& X) {
  msg::Pose p;
  p.position_m = v3(X.translation());
  p.orientation = quat(X.linear());
  return p;
}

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
  out.base_pose_I = pose(X_IB);
  out.base_twist_I.linear_m_s = v3(r.state.v_B_I);
  out.base_twist_I.angular_rad_s = v3(r.state.w_B_I);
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
  out.ee_pose_I = pose(r.X_IE);
  out.ee_twist_I.linear_m_s = v3(r.V_E.head<3>());
  out.ee_twist_I.angular_rad_s = v3(r.V_E.tail<3>());
  out.system_com_I_m = v3(r.com_I);
  out.linear_momentum_I_Ns = v3(r.P_I);
  out.angular_momentum_I_Nms = v3(r.L_I);
}

void fillTargetState(plant::Plant& p, msg::TargetState& out) {
  const plant::TargetMeasurement& t = p.target();
  out.pose_I = pose(t.X_IT);
  out.twist_I.linear_m_s = v3(t.v_T_I);
  out.twist_I.angular_rad_s = v3(t.w_T_I);
  out.grasp_pose_I = pose(t.X_IG);
  out.grasp_twist_I.linear_m_s = v3(t.v_G_I);
  out.grasp_twist_I.angular_rad_s = v3(t.w_T_I);
  out.euler_torque_T_Nm = v3(t.euler_torque_T_Nm);
  out.latched = p.latched();
}

void fillContactEvent(const plant::ContactEpisode& e, const plant::ContactSample& c, bool in_contact,
                      msg::ContactEvent& out) {
  out.contact_id = e.id;
  out.in_contact = in_contact;
  out.penetration_m = in_contact ? c.penetration_m : 0.0;
  out.penetration_rate_m_s = c.rate_m_s;
  out.normal_I = v3(c.normal_I);
  out.point_I_m = v3(c.point_I);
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
  rs.base_pose_I = pose(X_IB);
  rs.base_twist_I.linear_m_s = v3(r.state.v_B_I);
  rs.base_twist_I.angular_rad_s = v3(r.state.w_B_I);
  const int nj = p.model().nj();
  rs.q_rad.assign(r.state.theta_rad.data(), r.state.theta_rad.data() + nj);
  rs.qd_rad_s.assign(r.state.theta_dot_rad_s.data(), r.state.theta_dot_rad_s.data() + nj);
  rs.tau_applied_Nm.assign(r.tau_applied_Nm.data(), r.tau_applied_Nm.data() + nj);
  rs.at_limit = r.at_limit;
  rs.ee_pose_I = pose(r.X_IE);
  rs.ee_twist_I.linear_m_s = v3(r.V_E.head<3>());
  rs.ee_twist_I.angular_rad_s = v3(r.V_E.tail<3>());
  rs.system_com_I_m = v3(r.com_I);
  rs.linear_momentum_I_Ns = v3(r.P_I);
  rs.angular_momentum_I_Nms = v3(r.L_I);
  msg::TargetState& ts = out.target;
  ts.header.sim_time_s = c.time_s;
  ts.pose_I = pose(c.target.X_IT);
  ts.twist_I.linear_m_s = v3(c.target.v_T_I);
  ts.twist_I.angular_rad_s = v3(c.target.w_T_I);
  ts.grasp_pose_I = pose(c.target.X_IG);
  ts.grasp_twist_I.linear_m_s = v3(c.target.v_G_I);
  ts.grasp_twist_I.angular_rad_s = v3(c.target.w_T_I);
  ts.euler_torque_T_Nm = v3(c.target.euler_torque_T_Nm);
  ts.latched = true;
  out.grasp_in_ee = pose(c.X_EG);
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

RunSummary run(const NodeOptions& o) {
  using Clock = std::chrono::steady_clock;
  auto log = logger();
  const scenario::Scenario sc = scenario::loadScenario(o.scenario);
  plant::Plant plant(sc);
  const int nj = plant.model().nj();
  const double period = 1.0 / sc.control.rate_hz;
  const double end_time = o.end_time_s > 0 ? o.end_time_s : sc.sim.end_time_s;
  const bool realtime = o.realtime > 0;
  if (!(std::isfinite(o.wait_s) && o.wait_s > 0)) throw std::invalid_argument(fmt::format("--wait-s must be > 0, got {}", o.wait_s));
  if (!(std::isfinite(end_time) && end_time >= 0)) throw std::invalid_argument(fmt::format("--end-time must be >= 0, got {}", end_time));

  auto participant = bus::Participant::open({.vendor = o.vendor, .domain = o.domain, .run_id = o.run_id, .name = "plant", .net = o.net, .starts = {}});
  auto step_w = participant->createWriter(bus::kStepState);
  auto clock_w = participant->createWriter(bus::kClock);
  auto robot_w = participant->createWriter(bus::kRobotState);
  auto target_w = participant->createWriter(bus::kTargetState);
  auto contact_w = participant->createWriter(bus::kContactEvent);
  auto trace_w = participant->createWriter(bus::kContactTrace);
  auto capture_w = participant->createWriter(bus::kCaptureEvent);
  auto status_w = participant->createWriter(bus::kMissionStatus);
  auto cmd_r = participant->createReader(bus::kActuatorCommand);
  const auto wait = std::chrono::milliseconds(static_cast<long long>(o.wait_s * 1000));
  // Discovery waits in slices, so that a stop signal is honoured while waiting.
  const auto waitMatched = [&](auto& endpoint, int count) {
    return participant::waitForMatchUnlessStopped(endpoint, count, wait, o.stop);
  };
  if (!waitMatched(*cmd_r, 1)) {
    if (o.stop != nullptr && o.stop->load()) throw std::runtime_error("stopped by a signal before the run started");
    // Lockstep cannot step without a controller; real time runs on and its watchdog goes SAFE.
    if (!realtime) {
      throw std::runtime_error(fmt::format("no writer of grapple/actuator_command appeared within --wait-s {} s ({})",
                                           o.wait_s, cmd_r->describe()));
    }
    log->warn("no writer of grapple/actuator_command within {} s; running in real time, the watchdog will put the "
              "plant in SAFE", o.wait_s);
  }
  // The state is volatile: a reader that matches after step k never sees it (the logger would
  // miss the start). Wait for the readers the launcher expects (--readers): readers of the
  // state, on grapple/step_state (the mission's participants) or grapple/robot_state (anyone
  // else's controller, mission.md's topics). Default 1: the controller.
  const int readers = std::max(1, o.state_readers);
  const auto stateReaders = [&] { return step_w->matchedReaders() + robot_w->matchedReaders(); };
  {
    const auto deadline = Clock::now() + wait;
    while (stateReaders() < readers && Clock::now() < deadline && !(o.stop != nullptr && o.stop->load()))
      step_w->waitForMatch(step_w->matchedReaders() + 1, std::chrono::milliseconds(20));  // discovery, in slices
    if (stateReaders() < readers) {
      log->warn("fewer than {} reader(s) of the state within {} s ({}, {}); running anyway", readers, o.wait_s,
                step_w->describe(), robot_w->describe());
    }
  }
  if (o.clock_readers > 0 && !waitMatched(*clock_w, o.clock_readers)) {
    log->warn("fewer than {} reader(s) of grapple/clock within {} s ({}); running anyway", o.clock_readers, o.wait_s,
              clock_w->describe());
  }
  if (o.event_readers > 0 && !waitMatched(*contact_w, o.event_readers)) {
    log->warn("fewer than {} reader(s) of grapple/contact_event within {} s ({}); running anyway", o.event_readers,
              o.wait_s, contact_w->describe());
  }
  if (o.trace_readers > 0 && !waitMatched(*trace_w, o.trace_readers)) {
    log->warn("fewer than {} reader(s) of grapple/contact_trace within {} s ({}); running anyway", o.trace_readers,
              o.wait_s, trace_w->describe());
  }

  RunSummary sum;
  mission_log::StateDigest digest;  // state_digest (mission_log/state_digest.hpp)
  std::uint64_t seq_step = 0, seq_clock = 0, seq_robot = 0, seq_target = 0, seq_contact = 0, seq_trace = 0, seq_status = 0;
  // One sample per step for the mission's participants (grapple/step_state); its parts are the
  // samples of the three contract topics, written there too for whoever reads them.
  msg::StepState step_sample;
  msg::Clock& clk = step_sample.step_clock;
  msg::RobotState& rs = step_sample.robot;
  msg::TargetState& ts = step_sample.target;
  clk.dt_s = period;
  clk.mode = realtime ? msg::ClockMode::kRealtime : msg::ClockMode::kLockstep;
  clk.realtime_factor = realtime ? o.realtime : 0.0;
  msg::ContactTrace trace;
  msg::ActuatorCommand cmd;
  plant::Actuation act;
  act.joint_torque_Nm = Eigen::VectorXd::Zero(nj);
  const auto start = Clock::now();
  auto last_cmd_wall = start;
  bool safe = false;
  bool end_requested = false;  // a kEnd command was applied
  std::size_t episodes_seen = 0;  // episodes whose touch event was published
  std::size_t episodes_closed = 0;
  bool capture_sent = false;
  std::uint64_t limit_hits = 0;

  auto header = [&](msg::Header& h, std::uint64_t step, double t, std::uint64_t& seq) {
    h.step = step;
    h.sim_time_s = t;
    h.writer_id = "plant";
    h.seq = seq++;
  };
  auto enterSafe = [&](std::uint64_t step, const std::string& reason) {
    if (safe) return;
    safe = true;
    sum.safe = true;
    act.base_force_I_N.setZero();
    act.base_torque_I_Nm.setZero();
    act.joint_torque_Nm.setZero();
    plant.zeroActuation();
    msg::MissionStatus st;
    header(st.header, step, plant.time_s(), seq_status);
    st.phase = msg::Phase::kSafe;
    st.reason = reason;
    st.target_rate_rad_s = plant.target().w_T_I.norm();
    st.base_rate_rad_s = plant.robot().state.w_B_I.norm();
    status_w->write(st);
    log->error("SAFE: {}", reason);
  };
  // The step sample first (the controller waits on it); the contract topics only when someone
  // reads them: volatile samples nobody has matched are not kept, so skipping them changes
  // nothing on the wire and saves their serialization.
  auto writeState = [&] {
    step_w->write(step_sample);
    if (clock_w->matchedReaders() > 0) clock_w->write(clk);
    if (robot_w->matchedReaders() > 0) robot_w->write(rs);
    if (target_w->matchedReaders() > 0) target_w->write(ts);
  };
  auto publishState = [&](std::uint64_t k) {
    const double t = plant.time_s();
    header(clk.header, k, t, seq_clock);
    clk.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
    fillRobotState(plant, rs);
    header(rs.header, k, t, seq_robot);
    fillTargetState(plant, ts);
    header(ts.header, k, t, seq_target);
    header(step_sample.header, k, t, seq_step);
    digest.add(rs);
    digest.add(ts);
    writeState();
  };
  // The same samples again (same seq): a re-send is not a new state, and equal runs must keep
  // equal headers whatever discovery did.
  auto resendState = [&] { writeState(); };
  auto publishEvents = [&](std::uint64_t k) {
    const auto& eps = plant.episodes();
    const plant::ContactSample c = plant.contact();
    for (std::size_t i = episodes_closed; i < eps.size(); ++i) {
      const plant::ContactEpisode& e = eps[i];
      msg::ContactEvent ev;
      if (i >= episodes_seen) {  // touch
        fillContactEvent(e, c, true, ev);
        ev.force_N = e.peak_force_n > 0 && !e.active ? 0.0 : c.force_n;
        header(ev.header, k, e.start_time_s, seq_contact);
        contact_w->write(ev);
        episodes_seen = i + 1;
        log->info("contact {}: touch at t = {:.6f} s, v0 = {:.6g} m/s", e.id, e.start_time_s, e.onset_velocity_m_s);
        if (e.active) continue;
      }
      fillContactEvent(e, c, e.active, ev);
      header(ev.header, k, plant.time_s(), seq_contact);
      contact_w->write(ev);  // periodic while in contact; final on separation / latch
      if (!e.active) {
        episodes_closed = i + 1;
        // The episode's sub-step history, once, stamped with its end (docs/plant.md).
        const plant::ContactTrace* t = plant.trace(e.id);
        fillContactTrace(e, t, trace);
        header(trace.header, k, e.end_time_s, seq_trace);
        trace_w->write(trace);
        if (trace.truncated) {
          log->warn("contact {}: trace truncated ({} of {} sub-steps kept)", e.id, trace.force_N.size(),
                    t != nullptr ? t->substeps : 0);
        }
        log->info("contact {}: {} at t = {:.6f} s, peak {:.6g} N, impulse {:.6g} N s, duration {:.6g} s", e.id,
                  e.ended_by_latch ? "latched" : "separated", e.end_time_s, e.peak_force_n, e.impulse_n_s, e.duration_s);
      }
    }
    if (!capture_sent && plant.capture()) {
      msg::CaptureEvent ce;
      fillCaptureEvent(*plant.capture(), plant, ce);
      std::uint64_t seq = 0;
      header(ce.header, k, plant.capture()->time_s, seq);
      ce.robot.header = ce.header;
      ce.target.header = ce.header;
      capture_w->write(ce);
      capture_sent = true;
      log->info("capture at t = {:.6f} s", plant.capture()->time_s);
    }
  };
  // Commands from the run's one controller only (RunSummary::foreign_commands).
  participant::OneWriter controller_writer(std::string(bus::kActuatorCommand.name), "actuator commands", "the plant",
                                           "controller", o.strict_writers);
  auto fromTheController = [&](const msg::ActuatorCommand& c) {
    const bool ours = controller_writer.accept(*participant, *cmd_r, c.header.writer_id,
                                               [&](bool error, const std::string& line) {
                                                 if (error) log->error("{}", line);
                                                 else log->warn("{}", line);
                                               });
    sum.foreign_commands = controller_writer.refused();
    return ours;
  };
  auto applyCommand = [&](const msg::ActuatorCommand& c, std::uint64_t k) -> bool {
    plant::Actuation a;
    const std::string why = toActuation(c, nj, a);
    if (!why.empty()) {
      ++sum.rejected_commands;
      log->error("rejected actuator command for step {} from '{}': {}; not applied (previous command held)",
                 c.header.step, c.header.writer_id, why);
      return false;
    }
    if (c.mode == msg::CommandMode::kSafe) {
      enterSafe(k, fmt::format("controller '{}' requested SAFE at step {}", c.header.writer_id, c.header.step));
      return true;
    }
    if (c.mode == msg::CommandMode::kEnd && !end_requested) {
      end_requested = true;
      log->info("controller '{}' ended the run at step {}", c.header.writer_id, c.header.step);
    }
    if (!safe) {
      act = a;
      plant.setActuation(act);
    }
    return true;
  };

  const auto stopRequested = [&] { return o.stop != nullptr && o.stop->load(); };
  std::uint64_t k = 0;
  participant::StepProfile& prof = sum.profile;
  for (;; ++k) {
    prof.start();
    publishState(k);
    prof.lap(prof.publish_s);
    if (end_requested) {
      sum.ended_by = "controller";
      break;
    }
    if (plant.time_s() >= end_time - 1e-9) break;
    if (stopRequested()) {
      sum.ended_by = "signal";
      break;
    }
    if (!realtime && safe) {
      // Lockstep in SAFE (the commands stopped): zero actuation for the rest of the run, no
      // waiting; whatever still arrives is taken and dropped.
      while (cmd_r->take(cmd, std::chrono::nanoseconds(0))) {
      }
    } else if (!realtime) {
      // Lockstep: the command of step k; stale ones (earlier steps) are discarded.
      const auto deadline = Clock::now() + wait;
      auto resend = Clock::now() + std::chrono::milliseconds(500);
      bool got = false;
      while (!got && !stopRequested()) {
        const auto now = Clock::now();
        if (now >= deadline) {
          // The commands stopped (a controller that died or hangs): SAFE, as the real-time
          // watchdog does, and the run goes on to its end without commands; the summary says so.
          const std::string why = fmt::format("lockstep: no actuator command for step {} (t = {} s) within --wait-s {} s",
                                              k, plant.time_s(), o.wait_s);
          enterSafe(k, why);  // logs "SAFE: <why>"
          break;
        }
        if (k == 0 && now >= resend) {  // a reader may have matched after the first write
          resendState();
          resend = now + std::chrono::milliseconds(500);
        }
        if (!cmd_r->take(cmd, std::min<Clock::duration>(deadline - now, std::chrono::milliseconds(50)))) continue;
        if (!fromTheController(cmd)) continue;
        if (cmd.header.step < k) continue;  // stale
        if (cmd.header.step > k) {
          log->warn("discarded actuator command for future step {} (plant at step {})", cmd.header.step, k);
          continue;
        }
        applyCommand(cmd, k);
        got = true;
      }
      if (!got && !safe) {  // stopped while waiting: step k's state is the last one
        sum.ended_by = "signal";
        break;
      }
    } else {
      // Real time: the command of step k if it comes within this step's wall-clock slot (a
      // controller that keeps up then acts without a one-step delay; the slot's last quarter is
      // left for the step itself), else the newest one held (zero-order hold); the watchdog
      // puts the plant in SAFE when commands stop.
      const auto slot_end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                        (static_cast<double>(k) + 0.75) * period / o.realtime));
      bool have_k = false;
      auto take = [&](std::chrono::nanoseconds timeout) {
        if (!cmd_r->take(cmd, timeout)) return false;
        if (!fromTheController(cmd)) return true;
        if (applyCommand(cmd, k)) {
          last_cmd_wall = Clock::now();
          have_k = have_k || cmd.header.step >= k;
        }
        return true;
      };
      while (take(std::chrono::nanoseconds(0))) {
      }
      while (!have_k && !stopRequested()) {
        const auto now = Clock::now();
        if (now >= slot_end) break;
        take(std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::min<Clock::duration>(slot_end - now, std::chrono::milliseconds(50))));
      }
      const double age = std::chrono::duration<double>(Clock::now() - last_cmd_wall).count();
      if (!safe && age > sc.sim.watchdog_s) {
        enterSafe(k, fmt::format("watchdog: last valid actuator command is {:.3f} s old (sim.watchdog_s {} s)", age,
                                 sc.sim.watchdog_s));
      }
    }
    prof.lap(prof.wait_s);
    if (!plant.step(period)) {
      enterSafe(k, plant.fault());
      throw std::runtime_error(plant.fault());
    }
    publishEvents(k + 1);
    if (plant.jointLimitHits() != limit_hits) {  // reported when hit (the flags are in robot_state)
      limit_hits = plant.jointLimitHits();
      const plant::RobotMeasurement& r = plant.robot();
      std::string joints;
      for (int j = 0; j < nj; ++j) {
        if (r.at_limit[static_cast<std::size_t>(j)]) joints += (joints.empty() ? "" : ", ") + plant.model().jointNames()[static_cast<std::size_t>(j)];
      }
      log->warn("joint limit reached at t = {:.3f} s: {}", plant.time_s(), joints);
    }
    prof.lap(prof.compute_s);
    ++prof.steps;
    if (realtime) {
      std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(
                                                std::chrono::duration<double>(static_cast<double>(k + 1) * period / o.realtime)));
      prof.lap(prof.wait_s);
    }
  }
  sum.steps = k + 1;
  sum.sim_time_s = plant.time_s();
  sum.digest = digest.hex();
  participant::waitForAcknowledgments(stopRequested(), *step_w, *robot_w, *target_w, *clock_w, *contact_w, *trace_w, *capture_w,
                                        *status_w);
  return sum;
}

}  // namespace grapple::plant_node

// grapple-test-zero-commander: a trivial command source for the grapple-plant tests. For every
// robot_state it receives it answers an actuator_command of the same step with zero torques
// (mode torque), optionally a bad one at one step (--bad nan|count|mode --bad-step K), and stops
// answering after --answer N states; --end-step K answers step K with mode END. Exits after --idle-s without a robot_state
// (the first one: --start-s). Prints one line:
// "states N answered M rate_hz R" (R: receive rate of robot_state by wall clock, first 20 skipped)
// and the SAFE reasons it saw on mission_status. --secure DIR [--identity NAME]: as a DDS Security
// identity (default controller; docs/security.md).
#include <CLI/CLI.hpp>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "grapple/bus/bus.hpp"

int main(int argc, char** argv) {
  namespace bus = grapple::bus;
  namespace msg = grapple::msg;
  CLI::App app{"zero-torque command source for grapple-plant tests"};
  std::string dds, run_id, bad, secure, identity;
  int domain = 0;
  long answer = -1, bad_step = -1, end_step = -1;
  double idle_s = 5.0, start_s = -1.0;
  app.add_option("--dds", dds);
  app.add_option("--domain", domain);
  app.add_option("--run-id", run_id);
  app.add_option("--answer", answer, "answer at most N states (-1: all)");
  app.add_option("--bad", bad, "nan | count | mode")->check(CLI::IsMember({"nan", "count", "mode"}));
  app.add_option("--bad-step", bad_step);
  app.add_option("--idle-s", idle_s);
  app.add_option("--start-s", start_s, "wait this long for the first robot_state (default: --idle-s)");
  app.add_option("--end-step", end_step, "answer step K with mode END (the plant's last step)");
  app.add_option("--secure", secure, "DDS Security directory (scripts/make-security.sh)")
      ->check([](const std::string& d) { return bus::securityDirProblem(d); });
  app.add_option("--identity", identity, "with --secure: the identity to use (default: controller)")->needs("--secure");
  CLI11_PARSE(app, argc, argv);
  try {
    bus::ParticipantOptions po;
    po.vendor = dds.empty() ? bus::defaultVendor() : bus::parseVendor(dds);
    po.domain = domain;
    po.run_id = run_id;
    po.name = "controller";
    po.security = {.dir = secure, .identity = identity};
    auto p = bus::Participant::open(po);
    auto state_r = p->createReader(bus::kRobotState);
    auto status_r = p->createReader(bus::kMissionStatus);
    auto cmd_w = p->createWriter(bus::kActuatorCommand);
    auto contact_r = p->createReader(bus::kContactEvent);
    auto capture_r = p->createReader(bus::kCaptureEvent);
    auto trace_r = p->createReader(bus::kContactTrace);
    long contacts = 0, captures = 0, traces = 0;
    double peak_N = 0, trace_peak_N = 0;
    std::size_t trace_samples = 0;
    auto drainEvents = [&] {
      msg::ContactEvent ce;
      while (contact_r->take(ce, std::chrono::nanoseconds(0))) {
        ++contacts;
        peak_N = std::max(peak_N, ce.peak_force_N);
      }
      msg::CaptureEvent cap;
      while (capture_r->take(cap, std::chrono::nanoseconds(0))) ++captures;
      msg::ContactTrace tr;
      while (trace_r->take(tr, std::chrono::nanoseconds(0))) {
        ++traces;
        trace_samples += tr.force_N.size();
        for (double f : tr.force_N) trace_peak_N = std::max(trace_peak_N, f);
      }
    };
    msg::RobotState rs;
    msg::ActuatorCommand cmd;
    long states = 0, answered = 0;
    constexpr long kSkip = 20;
    long next_step = 0;
    std::uint64_t seq = 0;
    using Clock = std::chrono::steady_clock;
    Clock::time_point first{}, last{};
    std::string safe_reasons;
    const auto ms = [](double s) { return std::chrono::milliseconds(static_cast<long long>(s * 1000)); };
    while (state_r->take(rs, ms(states == 0 && start_s >= 0 ? start_s : idle_s))) {
      last = Clock::now();
      if (states == kSkip) first = last;  // rate after start-up (discovery can bunch the first ones)
      ++states;
      msg::MissionStatus st;
      while (status_r->take(st, std::chrono::nanoseconds(0))) {
        if (st.phase == msg::Phase::kSafe) safe_reasons += " [" + st.header.writer_id + ": " + st.reason + "]";
      }
      drainEvents();
      // A re-sent state (the plant repeats step 0 until it hears from us) is answered again but
      // not counted: --answer counts distinct steps.
      const bool repeat = answered > 0 && static_cast<long>(rs.header.step) < next_step;
      if (!repeat && answer >= 0 && answered >= answer) continue;
      cmd = msg::ActuatorCommand{};
      cmd.header.step = rs.header.step;
      cmd.header.sim_time_s = rs.header.sim_time_s;
      cmd.header.writer_id = "controller";
      cmd.header.seq = seq++;
      cmd.mode = msg::CommandMode::kTorque;
      cmd.joint_torque_Nm.assign(rs.q_rad.size(), 0.0);
      if (static_cast<long>(rs.header.step) == end_step) cmd.mode = msg::CommandMode::kEnd;
      if (static_cast<long>(rs.header.step) == bad_step) {
        if (bad == "nan") cmd.joint_torque_Nm[0] = std::nan("");
        if (bad == "count") cmd.joint_torque_Nm.resize(rs.q_rad.size() + 1, 0.0);
        if (bad == "mode") cmd.mode = static_cast<msg::CommandMode>(7);
      }
      cmd_w->write(cmd);
      if (!repeat) {
        ++answered;
        next_step = static_cast<long>(rs.header.step) + 1;
      }
    }
    msg::MissionStatus st;
    while (status_r->take(st, std::chrono::nanoseconds(0))) {
      if (st.phase == msg::Phase::kSafe) safe_reasons += " [" + st.header.writer_id + ": " + st.reason + "]";
    }
    drainEvents();
    const double span = std::chrono::duration<double>(last - first).count();
    // Peaks printed to round trip (%.17g): the test compares the trace's with the events' exactly.
    std::printf("states %ld answered %ld rate_hz %.3f contacts %ld peak_N %.17g captures %ld traces %ld "
                "trace_samples %zu trace_peak_N %.17g safe%s\n",
                states, answered, states > kSkip + 1 && span > 0 ? static_cast<double>(states - kSkip - 1) / span : 0.0,
                contacts, peak_N, captures, traces, trace_samples, trace_peak_N, safe_reasons.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zero-commander: %s\n", e.what());
    return 1;
  }
}

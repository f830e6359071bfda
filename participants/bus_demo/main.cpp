// grapple-bus-demo: publishes a 7-joint robot_state moving sinusoidally, the clock and a
// mission_status at --rate Hz, so the monitor and the README have traffic before the plant
// exists. Bad flags -> one line on stderr, exit 2.
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "grapple/bus/bus.hpp"
#include "grapple/participant/number_flags.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

struct Flags {
  std::string dds;
  int domain = 0;
  std::string run_id;
  double rate_hz = 10.0;
  long count = 0;         // 0 = unbounded
  double duration_s = 0;  // 0 = unbounded
  int wait_readers = 0;
};

int run(const Flags& f) {
  namespace bus = grapple::bus;
  bus::ParticipantOptions opt;
  opt.vendor = f.dds.empty() ? bus::defaultVendor() : bus::parseVendor(f.dds);
  opt.domain = f.domain;
  opt.run_id = f.run_id;
  opt.name = "bus-demo";
  auto participant = bus::Participant::open(opt);
  auto clock_w = participant->createWriter(bus::kClock);
  auto robot_w = participant->createWriter(bus::kRobotState);
  auto status_w = participant->createWriter(bus::kMissionStatus);
  if (f.wait_readers > 0) robot_w->requireMatch(f.wait_readers, std::chrono::seconds(30));

  constexpr int kJoints = 7;
  const double dt_s = 1.0 / f.rate_hz;
  grapple::msg::Clock clock;
  clock.dt_s = dt_s;
  grapple::msg::RobotState robot;
  robot.q_rad.assign(kJoints, 0.0);
  robot.qd_rad_s.assign(kJoints, 0.0);
  robot.tau_applied_Nm.assign(kJoints, 0.0);
  robot.at_limit.assign(kJoints, 0);
  grapple::msg::MissionStatus status;
  status.phase = grapple::msg::Phase::kApproach;
  status.reason = "bus demo";

  const auto start = std::chrono::steady_clock::now();
  auto next = start;
  for (std::uint64_t k = 0; !g_stop; ++k) {
    if (f.count > 0 && k >= static_cast<std::uint64_t>(f.count)) break;
    const double t_s = static_cast<double>(k) * dt_s;
    if (f.duration_s > 0 && t_s >= f.duration_s) break;
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    clock.wall_time_s = wall_s;
    for (int j = 0; j < kJoints; ++j) {
      const double w = 0.5 + 0.1 * j;  // [rad/s]
      robot.q_rad[j] = 0.5 * std::sin(w * t_s + j);
      robot.qd_rad_s[j] = 0.5 * w * std::cos(w * t_s + j);
    }
    status.target_rate_rad_s = 0.1 * std::exp(-0.05 * t_s);
    clock_w->publish(clock, k, t_s);  // the bus stamps writer_id ("bus-demo") and seq
    robot_w->publish(robot, k, t_s);
    status_w->publish(status, k, t_s);
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(dt_s));
    std::this_thread::sleep_until(next);
  }
  // Let reliable readers get the tail before the writers go away.
  clock_w->waitForAcknowledgments(std::chrono::seconds(2));
  robot_w->waitForAcknowledgments(std::chrono::seconds(2));
  status_w->waitForAcknowledgments(std::chrono::seconds(2));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"grapple-bus-demo: publish a sinusoidal 7-joint robot_state, clock and mission_status"};
  Flags f;
  app.add_option("--dds", f.dds, "cyclonedds | fastdds (default: $GRAPPLE_DDS, else cyclonedds)");
  app.add_option("--domain", f.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--run-id", f.run_id, "run id (DDS partition)");
  app.add_option("--rate", f.rate_hz, "publish rate [Hz]")->check(grapple::participant::kPositiveNumber);
  app.add_option("--count", f.count, "stop after N steps (0: no limit)")->check(grapple::participant::kNonNegativeNumber);
  app.add_option("--duration", f.duration_s, "stop after S seconds of sim time (0: no limit)")
      ->check(grapple::participant::kNonNegativeNumber);
  app.add_option("--wait-readers", f.wait_readers, "wait for N robot_state readers first");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "grapple-bus-demo: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    return run(f);
  } catch (const grapple::bus::BusError& e) {
    std::fprintf(stderr, "grapple-bus-demo: %s\n", e.what());
    return 2;
  }
}

// grapple-bus-roundtrip: ping-pong of a small sample over the bus.
//   pong: takes grapple/clock, answers each with a grapple/actuator_command of the same seq
//         (--profile event: grapple/mission_status answered by grapple/contact_event).
//   ping: after a warm-up, times --count round trips (write clock, take the answer) and prints
//         one line: median / p99 / mean [us] and round trips per second.
// Both sides block in a bus WaitSet (--wait waitset, default: what lockstep participants use)
// or in Reader::take(timeout) (--wait take); either way the vendor's own wait primitive.
// Both a small Clock (~70 B) and an ActuatorCommand with no joints (~100 B) on the wire.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "grapple/bus/bus.hpp"

namespace bus = grapple::bus;
using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

namespace {

struct Flags {
  std::string role;
  std::string dds = "cyclonedds";
  int domain = 77;
  std::string run_id = "roundtrip";
  long count = 10000;
  long warmup = 500;
  std::string profile = "state";  // state: clock -> actuator_command; event: mission_status -> contact_event
  std::string wait = "waitset";   // waitset | take
};

// Takes the next sample of `r` within `timeout`, blocking in `ws` (r attached as 0) or in take().
template <class T>
bool next(bus::Reader<T>& r, bus::WaitSet* ws, T& out, std::chrono::nanoseconds timeout) {
  if (ws == nullptr) return r.take(out, timeout);
  const SteadyClock::time_point deadline = SteadyClock::now() + timeout;
  while (true) {
    if (ws->waitUntil(deadline).empty()) return false;
    if (r.take(out, std::chrono::nanoseconds(0))) return true;
  }
}

std::unique_ptr<bus::WaitSet> waitSetFor(const Flags& f, bus::Participant& p, bus::ReaderBase& r) {
  if (f.wait != "waitset") return nullptr;
  auto ws = p.createWaitSet();
  ws->attach(r);
  return ws;
}

std::unique_ptr<bus::Participant> open(const Flags& f, const char* name) {
  bus::ParticipantOptions o;
  o.vendor = bus::parseVendor(f.dds);
  o.domain = f.domain;
  o.run_id = f.run_id;
  o.name = name;
  return bus::Participant::open(o);
}

template <class Ping, class Pong>
int pong(const Flags& f, const bus::Topic<Ping>& ping_topic, const bus::Topic<Pong>& pong_topic) {
  auto p = open(f, "pong");
  auto in = p->createReader(ping_topic);
  auto out = p->createWriter(pong_topic);
  in->requireMatch(1, 30s);
  out->requireMatch(1, 30s);
  auto ws = waitSetFor(f, *p, *in);
  Ping ping;
  Pong answer;
  answer.header.writer_id = "pong";
  while (next(*in, ws.get(), ping, 5s)) {  // the pinger going quiet ends the pong
    answer.header.seq = ping.header.seq;
    answer.header.step = ping.header.step;
    out->write(answer);
  }
  return 0;
}

template <class Ping, class Pong>
int ping(const Flags& f, const bus::Topic<Ping>& ping_topic, const bus::Topic<Pong>& pong_topic) {
  auto p = open(f, "ping");
  auto out = p->createWriter(ping_topic);
  auto in = p->createReader(pong_topic);
  out->requireMatch(1, 30s);
  in->requireMatch(1, 30s);
  auto ws = waitSetFor(f, *p, *in);
  Ping sample;
  sample.header.writer_id = "ping";
  Pong answer;
  std::uint64_t seq = 0;
  // Warm-up; the first pings may be lost while the pong's reader still matches us, so resend.
  for (long ok = 0; ok < f.warmup;) {
    sample.header.seq = ++seq;
    out->write(sample);
    while (next(*in, ws.get(), answer, 200ms) && answer.header.seq != seq) {
    }
    if (answer.header.seq == seq) ++ok;
  }
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<std::size_t>(f.count));
  const SteadyClock::time_point start = SteadyClock::now();
  for (long i = 0; i < f.count; ++i) {
    sample.header.seq = ++seq;
    const SteadyClock::time_point t0 = SteadyClock::now();
    out->write(sample);
    do {
      if (!next(*in, ws.get(), answer, 5s)) throw bus::BusError(fmt::format("no pong for ping {}", seq));
    } while (answer.header.seq != seq);
    rtt_us.push_back(std::chrono::duration<double, std::micro>(SteadyClock::now() - t0).count());
  }
  const double total_s = std::chrono::duration<double>(SteadyClock::now() - start).count();
  std::sort(rtt_us.begin(), rtt_us.end());
  const auto pct = [&](double q) { return rtt_us[static_cast<std::size_t>(q * (rtt_us.size() - 1))]; };
  double mean = 0;
  for (double v : rtt_us) mean += v;
  mean /= static_cast<double>(rtt_us.size());
  std::printf("%-10s %-5s %-7s round trips %ld  median %.1f us  p99 %.1f us  mean %.1f us  rate %.0f rt/s\n",
              f.dds.c_str(), f.profile.c_str(), f.wait.c_str(), f.count, pct(0.5), pct(0.99), mean,
              static_cast<double>(f.count) / total_s);
  return 0;
}

int run(const Flags& f) {
  if (f.profile == "event") {
    return f.role == "ping" ? ping(f, bus::kMissionStatus, bus::kContactEvent)
                            : pong(f, bus::kMissionStatus, bus::kContactEvent);
  }
  return f.role == "ping" ? ping(f, bus::kClock, bus::kActuatorCommand)
                          : pong(f, bus::kClock, bus::kActuatorCommand);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"grapple-bus-roundtrip"};
  Flags f;
  app.add_option("role", f.role)->required()->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--dds", f.dds);
  app.add_option("--domain", f.domain);
  app.add_option("--run-id", f.run_id);
  app.add_option("--count", f.count);
  app.add_option("--warmup", f.warmup);
  app.add_option("--profile", f.profile, "state (synchronous) or event (paced, transient-local)")
      ->check(CLI::IsMember({"state", "event"}));
  app.add_option("--wait", f.wait, "waitset (bus WaitSet) or take (Reader::take with time-out)")
      ->check(CLI::IsMember({"waitset", "take"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "grapple-bus-roundtrip: %s\n", e.what());
    return 2;
  }
  try {
    return run(f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-bus-roundtrip: %s\n", e.what());
    return 1;
  }
}

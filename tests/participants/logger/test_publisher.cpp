// grapple-test-logger-publisher: writes makeSample<T>(k) (samples.hpp) for k = 0..count-1 on
// each listed topic, at --rate rounds per second, so the logger tests can rebuild every sample.
// --gap-at K skips round K (seq keeps counting rounds, so the logger sees a one-sample gap);
// --terminal PHASE writes one more mission_status with that phase at the end; --no-wait T,...
// names topics whose writers need no matched reader before the first round.
// Prints {"sent": {topic: n}} on stdout when done. Bad flags -> exit 2.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <functional>
#include <memory>
#include <thread>

#include <CLI/CLI.hpp>

#include "grapple/bus/bus.hpp"
#include "grapple/monitor/topic_table.hpp"
#include "samples.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

struct Flags {
  std::string dds = "cyclonedds";
  int domain = 0;
  std::string run_id;
  std::vector<std::string> topics{"clock", "robot_state", "actuator_command", "mission_status"};
  long count = 100;    // 0: until SIGTERM
  double rate_hz = 0;  // 0: as fast as the writers take them
  long gap_at = -1;
  int wait_readers = 1;
  int settle_ms = 500;
  double linger_s = 0;
  std::string terminal;
  std::string writer_id = "test-pub";
  std::vector<std::string> no_wait;  // topics without an expected reader
};

struct AnyWriter {
  std::string topic;
  std::function<void(std::uint64_t k)> write;
  std::function<void(int)> requireMatch;
  std::function<void()> waitAcks;
  std::uint64_t sent = 0;
  bool wait = true;
};

int run(const Flags& f) {
  namespace bus = grapple::bus;
  namespace mon = grapple::monitor;
  bus::ParticipantOptions po;
  po.vendor = bus::parseVendor(f.dds);
  po.domain = f.domain;
  po.run_id = f.run_id;
  po.name = "test-publisher";
  const auto participant = bus::Participant::open(po);
  std::vector<std::unique_ptr<AnyWriter>> writers;
  for (const std::string& name : f.topics) {
    const mon::TopicEntry& e = mon::resolveTopic(name);
    auto w = std::make_unique<AnyWriter>();
    w->topic = std::string(e.name);
    for (const std::string& n : f.no_wait) w->wait = w->wait && &mon::resolveTopic(n) != &e;
    mon::visitTopic(e, [&](const auto& topic) {
      using T = typename std::decay_t<decltype(topic)>::Message;
      std::shared_ptr<bus::Writer<T>> writer = participant->createWriter(topic);
      const std::string id = f.writer_id;
      w->write = [writer, id](std::uint64_t k) { writer->write(grapple::logger_test::makeSample<T>(k, k, id)); };
      w->requireMatch = [writer](int n) { writer->requireMatch(n, std::chrono::seconds(30)); };
      w->waitAcks = [writer] { writer->waitForAcknowledgments(std::chrono::seconds(10)); };
    });
    writers.push_back(std::move(w));
  }
  if (f.wait_readers > 0) {
    for (const auto& w : writers) {
      if (w->wait) w->requireMatch(f.wait_readers);
    }
    // The reader may match us a little after we matched it (bus/README.md "Known limits").
    std::this_thread::sleep_for(std::chrono::milliseconds(f.settle_ms));
  }
  const auto period = f.rate_hz > 0 ? std::chrono::duration<double>(1.0 / f.rate_hz) : std::chrono::duration<double>(0);
  auto next = std::chrono::steady_clock::now();
  std::uint64_t k = 0;
  for (; !g_stop && (f.count == 0 || k < static_cast<std::uint64_t>(f.count)); ++k) {
    if (static_cast<long>(k) != f.gap_at) {
      for (const auto& w : writers) {
        w->write(k);
        ++w->sent;
      }
    }
    if (f.rate_hz > 0) {
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
  }
  std::unique_ptr<bus::Writer<grapple::msg::MissionStatus>> status;  // alive while lingering (TL)
  if (!f.terminal.empty()) {
    status = participant->createWriter(bus::kMissionStatus);
    if (f.wait_readers > 0) {
      status->requireMatch(f.wait_readers, std::chrono::seconds(30));
      std::this_thread::sleep_for(std::chrono::milliseconds(f.settle_ms));
    }
    grapple::msg::MissionStatus s = grapple::logger_test::makeSample<grapple::msg::MissionStatus>(k, 0, "terminal-pub");
    s.phase = mon::parsePhase(f.terminal);
    status->write(s);
    status->waitForAcknowledgments(std::chrono::seconds(10));
  }
  for (const auto& w : writers) w->waitAcks();
  std::string sent;
  for (const auto& w : writers) {
    sent += (sent.empty() ? "" : ",") + std::string("\"") + w->topic + "\":" + std::to_string(w->sent);
  }
  std::printf("{\"sent\":{%s}}\n", sent.c_str());
  std::fflush(stdout);
  const auto linger_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(f.linger_s);
  while (!g_stop && std::chrono::steady_clock::now() < linger_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"grapple-test-logger-publisher: deterministic samples for the logger tests"};
  Flags f;
  app.add_option("--dds", f.dds);
  app.add_option("--domain", f.domain);
  app.add_option("--run-id", f.run_id);
  app.add_option("--topics", f.topics)->delimiter(',');
  app.add_option("--count", f.count);
  app.add_option("--rate", f.rate_hz);
  app.add_option("--gap-at", f.gap_at);
  app.add_option("--wait-readers", f.wait_readers);
  app.add_option("--settle-ms", f.settle_ms);
  app.add_option("--linger", f.linger_s);
  app.add_option("--terminal", f.terminal);
  app.add_option("--writer-id", f.writer_id);
  app.add_option("--no-wait", f.no_wait)->delimiter(',');
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    return run(f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-test-logger-publisher: %s\n", e.what());
    return 1;
  }
}

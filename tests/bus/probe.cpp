// grapple-bus-probe: the other side of the conformance tests (tests/bus/conformance_test.cpp).
//   write  --topic T [--count N] [--sizes a,b,..] [--first I] [--wait-readers K] [--writer-id W]
//          writes samples makeSample(first+k, sizes[k % len]), waits for acknowledgments, prints
//          "WROTE N", then lingers until its stdin closes (transient-local data stays available).
//          --go: after matching print "MATCHED" and write only once "GO" arrives on stdin.
//   read   --topic T|all [--count N] [--sizes ..] [--first I] [--slow-us U]
//          prints "READY" once its readers exist, "MATCHED" once each has a writer, takes N samples per topic, compares each with
//          the expected sample in order; prints "OK N" (exit 0) or "FAIL <why>" (exit 1).
// Common: --dds V --domain D --run-id R. Errors: one line on stderr, exit 2.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <functional>

#include "grapple/bus/bus.hpp"
#include "samples.hpp"

namespace bus = grapple::bus;
using namespace std::chrono_literals;

namespace {

struct Flags {
  std::string command;
  std::string dds = "cyclonedds";
  int domain = 0;
  std::string run_id;
  std::string topic;
  long count = 1;
  std::vector<std::size_t> sizes{7};
  std::uint64_t first = 0;
  int wait_readers = 1;
  std::string writer_id;
  long slow_us = 0;
  long timeout_ms = 30000;
  bool go = false;
  std::size_t max_state_size = 0;  // caps sizes on state/command topics (0: no cap)
};

std::size_t sizeOf(const Flags& f, long k) { return f.sizes[static_cast<std::size_t>(k) % f.sizes.size()]; }
template <class T>
std::size_t sizeOf(const Flags& f, const bus::Topic<T>& topic, long k) {
  const bool state = topic.qos == bus::QosProfile::kState || topic.qos == bus::QosProfile::kCommand;
  return state && f.max_state_size > 0 ? std::min(sizeOf(f, k), f.max_state_size) : sizeOf(f, k);
}

void lingerUntilStdinCloses() {
  std::string line;
  while (std::getline(std::cin, line)) {
  }
}

template <class T>
int write(bus::Participant& p, const bus::Topic<T>& topic, const Flags& f) {
  auto w = p.createWriter(topic);
  if (f.wait_readers > 0) w->requireMatch(f.wait_readers, 20s);
  if (f.go) {
    // Handshake: the reader side also has to match us before volatile samples are safe.
    std::printf("MATCHED\n");
    std::fflush(stdout);
    std::string line;
    if (!std::getline(std::cin, line) || line != "GO") return 0;
  }
  for (long k = 0; k < f.count; ++k) {
    T s = bus::testing::makeSample<T>(f.first + static_cast<std::uint64_t>(k), sizeOf(f, topic, k));
    if (!f.writer_id.empty()) s.header.writer_id = f.writer_id;
    w->write(s);
    if (f.slow_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(f.slow_us));  // a slow writer
  }
  if (!w->waitForAcknowledgments(20s)) throw bus::BusError(w->describe() + ": no acknowledgments");
  std::printf("WROTE %ld\n", f.count);
  std::fflush(stdout);
  lingerUntilStdinCloses();
  return 0;
}

// Readers on one topic or all. Sample k of every topic is checked before sample k+1 of any,
// and "GOT k" printed after each round, so a test can write in lockstep with the probe (needed
// for keep-last topics, whose history would otherwise drop all but the latest).
struct AnyReader {
  std::function<bool(long, std::string&)> check;  // checks sample k
  std::function<bool()> matched;
};

template <class T>
bool checkOne(bus::Reader<T>& r, T& got, const bus::Topic<T>& topic, const Flags& f, long k,
              std::string& why) {
  if (!r.take(got, std::chrono::milliseconds(f.timeout_ms))) {
    why = fmt::format("{}: sample {} of {} not received within {} ms", topic.name, k, f.count,
                      f.timeout_ms);
    return false;
  }
  const std::uint64_t index = f.first + static_cast<std::uint64_t>(k);
  if (got.header.seq != index) {
    why = fmt::format("{}: sample {} has index {}, expected {} (lost or reordered)", topic.name, k,
                      got.header.seq, index);
    return false;
  }
  if (!(got == bus::testing::makeSample<T>(index, sizeOf(f, topic, k)))) {
    why = fmt::format("{}: sample {} (index {}) differs from what was written", topic.name, k,
                      index);
    return false;
  }
  return true;
}

int read(bus::Participant& p, const Flags& f) {
  std::vector<AnyReader> readers;
  bus::forEachTopic([&](const auto& topic) {
    if (f.topic != "all" && f.topic != topic.name) return;
    using T = typename std::decay_t<decltype(topic)>::Message;
    std::shared_ptr<bus::Reader<T>> r = p.createReader(topic);
    auto got = std::make_shared<T>();
    readers.push_back({[r, got, &topic, &f](long k, std::string& why) {
                         return checkOne(*r, *got, topic, f, k, why);
                       },
                       [r] { return r->waitForMatch(1, 20s); }});
  });
  if (readers.empty()) throw bus::BusError("unknown topic '" + f.topic + "'");
  std::printf("READY\n");
  std::fflush(stdout);
  for (AnyReader& r : readers) {
    if (!r.matched()) {
      std::printf("FAIL no writer matched within 20 s\n");
      return 1;
    }
  }
  std::printf("MATCHED\n");
  std::fflush(stdout);
  for (long k = 0; k < f.count; ++k) {
    for (AnyReader& r : readers) {
      std::string why;
      if (!r.check(k, why)) {
        std::printf("FAIL %s\n", why.c_str());
        return 1;
      }
    }
    if (f.slow_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(f.slow_us));
    if (f.count <= 100) {
      std::printf("GOT %ld\n", k);
      std::fflush(stdout);
    }
  }
  std::printf("OK %ld\n", f.count);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"grapple-bus-probe"};
  Flags f;
  app.add_option("command", f.command)->required()->check(CLI::IsMember({"write", "read"}));
  app.add_option("--dds", f.dds);
  app.add_option("--domain", f.domain);
  app.add_option("--run-id", f.run_id);
  app.add_option("--topic", f.topic)->required();
  app.add_option("--count", f.count);
  app.add_option("--sizes", f.sizes)->delimiter(',');
  app.add_option("--first", f.first);
  app.add_option("--wait-readers", f.wait_readers);
  app.add_option("--writer-id", f.writer_id);
  app.add_option("--slow-us", f.slow_us, "read: pause after each sample; write: between samples");
  app.add_option("--timeout-ms", f.timeout_ms);
  app.add_option("--max-state-size", f.max_state_size, "cap sizes on state/command topics");
  app.add_flag("--go", f.go, "write: print MATCHED, then wait for a GO line on stdin");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "grapple-bus-probe: %s\n", e.what());
    return 2;
  }
  try {
    bus::ParticipantOptions opt;
    opt.vendor = bus::parseVendor(f.dds);
    opt.domain = f.domain;
    opt.run_id = f.run_id;
    opt.name = "probe";
    auto p = bus::Participant::open(opt);
    if (f.command == "read") return read(*p, f);
    int rc = -1;
    bus::forEachTopic([&](const auto& topic) {
      if (topic.name == f.topic) rc = write(*p, topic, f);
    });
    if (rc < 0) throw bus::BusError("unknown topic '" + f.topic + "'");
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grapple-bus-probe: %s\n", e.what());
    std::printf("FAIL %s\n", e.what());
    return 2;
  }
}

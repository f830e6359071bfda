// grapple-monitor: a `ros2 topic`-like CLI (list, echo, hz, info) on grapple's bus.
// main.cpp only installs the Ctrl-C handler and calls monitorMain(). The parts that need no
// DDS (flag parsing, the echo/hz loops over a SampleSource, list/info formatting) are separate
// functions so they are tested without a bus.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "grapple/bus/bus.hpp"
#include "grapple/monitor/json.hpp"

#include "grapple/bus/bus.hpp"
#include "grapple/monitor/field.hpp"
#include "grapple/monitor/topic_table.hpp"

namespace grapple::monitor {

// Exit codes.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 1;    // bad flag, topic, field, vendor; a bus error
inline constexpr int kExitTimeout = 2;  // --timeout expired before the data asked for

enum class Command { kList, kEcho, kHz, kInfo };

struct Options {
  Command command = Command::kList;
  std::string vendor = "cyclonedds";  // validated: cyclonedds | fastdds
  int domain = 0;
  std::string run_id;                 // "" = every partition for list/info, default for echo/hz
  std::optional<double> timeout_s;    // echo/hz: longest silence; list/info: discovery time
  bool json = false;                  // one JSON object per line
  const TopicEntry* topic = nullptr;  // echo/hz/info
  std::optional<std::size_t> count;   // echo: samples (--once = 1); hz: reports
  std::optional<FieldPath> field;     // echo --field
  std::size_t max_array = 0;          // echo --max-array (YAML only)
  std::size_t window = 1000;          // hz --window (periods)
  bus::NetworkOptions net;            // --iface / --peers (docs/distributed.md)
  bool print_dds_config = false;      // --print-dds-config: print it, no subcommand needed
  bus::SecurityOptions security;      // --secure DIR [--identity NAME] (docs/security.md)
};

// Parses argv. Returns Options, or an exit code after printing: --help to `out` (0), or a
// one-line error "grapple-monitor: error: ..." to `err` (kExitUsage). The default --dds comes
// from GRAPPLE_DDS, else cyclonedds.
std::variant<Options, int> parseCommandLine(int argc, const char* const* argv, std::ostream& out,
                                            std::ostream& err);

// Where echo/hz get samples from: the bus reader, or a fake in tests.
class SampleSource {
 public:
  virtual ~SampleSource() = default;
  // Waits up to `timeout` for the next sample; fills *out (when not null) with its JSON.
  virtual bool next(Json* out, std::chrono::nanoseconds timeout) = 0;
};

struct RunContext {
  std::ostream& out;
  std::ostream& err;
  const std::atomic<bool>& stop;    // set by the Ctrl-C handler
  std::function<double()> now_s;    // monotonic seconds; steady_clock unless a test injects one
};

// The loops behind `echo` and `hz`. Return an exit code; stop cleanly (kExitOk) when ctx.stop.
int runEcho(SampleSource& source, const Options& options, RunContext& ctx);
int runHz(SampleSource& source, const Options& options, RunContext& ctx);

// Keeps only the endpoints in partition `run_id` ("" keeps all) and recounts writers/readers;
// topics left without endpoints are dropped.
std::vector<bus::TopicInfo> filterByRun(const std::vector<bus::TopicInfo>& topics,
                                        const std::string& run_id);
// `list`: one line (or JSON object) per topic.
void printList(const std::vector<bus::TopicInfo>& topics, bool json, std::ostream& out);
// `info`: the topic's table entry and what discovery saw of it (nullptr: nothing).
void printInfo(const TopicEntry& topic, const bus::TopicInfo* seen, bool json,
               std::ostream& out);

// Opens the bus and runs the command. Throws BusError (monitorMain turns it into one line).
int runCommand(const Options& options, RunContext& ctx);

// The whole program: parse, run, one-line errors, exit code.
int monitorMain(int argc, const char* const* argv, const std::atomic<bool>& stop);

}  // namespace grapple::monitor

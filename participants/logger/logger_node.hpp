// grapple-logger as a library (style.md 3): one reader per topic of the run with the topic's own
// QoS profile (keep-all reliable for states and commands, transient-local for plans and events,
// so a late logger still gets them), each sample as JSON (grapple_introspect) into the SQLite
// file of log_store.hpp, samples_lost from header.seq, and the exit summary. docs/logger.md.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "grapple/bus/bus.hpp"
#include "grapple/participant/node_options.hpp"
#include "grapple/monitor/json.hpp"
#include "log_store.hpp"

namespace grapple::logger_node {

struct NodeOptions : participant::CommonOptions {
  // scenario: optional, only recorded in the run table; realtime: accepted with the common
  // flags, unused; wait_s (30 s): with wait_writers, how long to wait for them.
  NodeOptions() { wait_s = 30.0; }
  // Before the logger reads contact_trace (which the plant waits for before step 0, with
  // --trace-readers): this many writers matched on these topics (names as resolveTopic accepts),
  // as the logger sees them. A writer's own wait for its readers is one-sided: across hosts the
  // writer can see the logger's reader well before the logger sees the writer, and a volatile
  // topic's first samples then never reach the log (seen: 200-600 actuator commands). Empty: none.
  std::map<std::string, int> wait_writers;
  std::string log;               // "" = defaultLogPath(run_id)
  std::vector<std::string> topics;  // names as resolveTopic accepts; empty = all (monitor::topicTable())
  bool until_terminal = false;   // stop drain_s after a terminal MissionStatus
  double drain_s = 1.0;          // [s wall]
  double timeout_s = 0.0;        // stop after this long without any sample [s wall]; 0 = never
  StoreOptions store;
};

struct RunSummary {
  std::string log;
  std::uint64_t samples_logged = 0;
  std::uint64_t samples_lost = 0;            // samples the log lacks: seq gaps + missed at start
  std::uint64_t samples_missed_at_start = 0; // sum of each writer's first seq (sent before we matched)
  std::uint64_t samples_unloggable = 0;      // taken but not logged: header.sim_time_s not finite
  std::vector<TopicStats> topics;  // in topic-table order
  std::string stop_reason;         // "signal" | "terminal" | "timeout"
  std::string terminal_phase;      // with "terminal": STABILIZED | ABORTED | SAFE | TIMEOUT
  double wall_time_s = 0.0;        // logger start to close
  double cpu_time_s = 0.0;         // user + system CPU of this process
  std::uint64_t commits = 0;       // batches committed
};

// grapple-<run-id>.sqlite, or grapple-<UTC yyyymmdd-hhmmss>.sqlite without a run id.
std::string defaultLogPath(const std::string& run_id);

// The exit line: {"log", "samples_logged", "samples_lost", "samples_missed_at_start", "samples_unloggable",
// "stop_reason", ["terminal_phase"], "wall_time_s", "cpu_time_s", "commits", "topics": {name:
// {"logged", "lost", "gaps", "missed_at_start", "duplicates", "restarts", "writers"}}}.
// lost = gaps (between received samples) + missed_at_start (before the first one), per writer.
monitor::Json summaryJson(const RunSummary& s);

// Opens the log first (a bad path fails before any DDS start-up), then the participant and
// readers; logs until `stop` (SIGINT/SIGTERM), a terminal status + drain, or the timeout; drains
// what already arrived, flushes and closes the file. Prints one line to stderr once the readers
// exist ("grapple-logger: logging N topics ... to FILE"). Throws LogError, BusError, monitor::TopicError (bad --topics).
RunSummary run(const NodeOptions& options, const std::atomic<bool>& stop);

}  // namespace grapple::logger_node

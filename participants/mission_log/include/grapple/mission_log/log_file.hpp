// A grapple SQLite log (written by grapple-logger, docs/logger.md), opened read-only. Every
// failure throws LogFileError naming the file and what is wrong with it: not a file, not SQLite,
// not a grapple log (no run/samples tables), truncated (SQLite reports a malformed image).
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;

namespace grapple::mission_log {

class LogFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The run table's row (one per log).
struct RunRow {
  std::string run_id, vendor, scenario_path, topics, grapple_version, host;
  int domain = 0;
  int schema_version = 0;
  double start_wall_time = 0.0;
  std::optional<double> end_wall_time;
  std::string stop_reason;
  bool clean_shutdown = false;  // the logger closed the log itself (not killed)
  std::optional<long long> samples_logged, samples_lost;
};

// Steps missing from one writer's samples of a topic, between two logged ones (a logger that
// was down: its gap).
struct StepGap {
  std::string writer_id;
  unsigned long long from_step = 0, to_step = 0;  // the first and last missing step
  bool tail = false;  // the steps after the last logged one (no logged step follows them)
};

// One logged sample.
struct SampleRow {
  long long id = 0;
  std::string_view topic, writer_id, payload;  // valid during the callback only
  unsigned long long step = 0;
  double sim_time_s = 0.0;
  double receive_wall_time = 0.0;  // Unix time the logger took it [s]
};

class LogFile {
 public:
  explicit LogFile(const std::string& path);
  ~LogFile();
  LogFile(const LogFile&) = delete;
  LogFile& operator=(const LogFile&) = delete;

  const std::string& path() const { return path_; }
  const RunRow& run() const { return run_; }
  // The scenario YAML and the robot URDF as they were when the run started (table `sources`,
  // docs/logger.md); empty when the log predates it or the logger had no scenario.
  const std::string& scenarioText() const { return scenario_text_; }
  const std::string& scenarioSourcePath() const { return scenario_source_path_; }
  const std::string& robotUrdfText() const { return robot_urdf_text_; }
  const std::string& robotUrdfSourcePath() const { return robot_urdf_source_path_; }
  // The launcher's summary JSON (table `summary`), empty when no launcher wrote one.
  const std::string& summaryJson() const { return summary_json_; }

  // Calls f for every sample of the given topics (all topics when empty), in logged order.
  void forEachSample(const std::vector<std::string_view>& topics, const std::function<void(const SampleRow&)>& f) const;
  // Samples per topic.
  long long count(std::string_view topic) const;
  // The gaps in the steps of a topic's samples, per writer, in step order; with `steps_run` (the
  // writer's step count, e.g. the plant's summary) also the steps after the last logged one, as a
  // gap with `tail` (a logger killed for good, or stopped before it took everything).
  std::vector<StepGap> stepGaps(std::string_view topic, std::optional<unsigned long long> steps_run = std::nullopt) const;

  // Writes (replaces) the summary table: grapple-launch, after the logger closed the log.
  static void writeSummary(const std::string& path, const std::string& summary_json);

 private:
  [[noreturn]] void fail(const std::string& what) const;
  bool hasTable(const char* name) const;
  std::string path_;
  sqlite3* db_ = nullptr;
  RunRow run_;
  std::string scenario_text_, scenario_source_path_, robot_urdf_text_, robot_urdf_source_path_, summary_json_;
};

}  // namespace grapple::mission_log

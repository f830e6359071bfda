// The logger's SQLite file (docs/logger.md has the schema and example queries). No DDS here:
// rows in, batched transactions out, so it is tested and benchmarked without a bus.
//
// Durability: WAL journal, synchronous=NORMAL. Rows are inserted into an open transaction that
// is committed every `batch_rows` rows or `batch_s` seconds, whichever comes first. A committed
// batch survives a crash of the logger (SIGKILL, abort); a crash loses at most the open batch,
// i.e. at most min(batch_rows rows, batch_s seconds of traffic). A power loss may also lose the
// last committed batches (synchronous=NORMAL does not fsync every commit in WAL mode).
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "grapple/bus/messages.hpp"

namespace grapple::logger_node {

// Bad log path, SQLite failure: the message names the file.
class LogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The `run` table's row, written at open and completed at close.
struct RunInfo {
  std::string run_id;
  std::string vendor;
  int domain = 0;
  std::string scenario;          // path as given, "" when none
  std::string topics;            // comma-separated full names the logger subscribed to
  std::string grapple_version;
  std::string host;
  std::int64_t pid = 0;
  double start_wall_time = 0.0;  // Unix time [s]
  // Files the run was made from, as they were at its start (table `sources`), so a log alone
  // tells the run (grapple-analyze report): role "scenario" (the YAML) and "robot" (its URDF).
  struct Source {
    std::string role, path, text;
  };
  std::vector<Source> sources;
};

struct StoreOptions {
  std::size_t batch_rows = 1000;  // commit after this many rows ...
  double batch_s = 0.1;           // ... or when the open batch is this old [s]
  bool overwrite = false;         // replace an existing file (else it is an error)
  // Continue an existing log of the same run (a restarted logger): no new schema or run row, a
  // row in `logger_restarts`; the gap's samples are counted lost from their seq (seq_gaps).
  bool append = false;
};

// What a log holds already, per topic and writer (LogStore::logged), to continue it.
struct LoggedWriter {
  std::string topic, writer_id;
  std::uint64_t first_seq = 0, last_seq = 0, rows = 0;
};

// Per-topic counts written to `topic_stats` at close.
struct TopicStats {
  std::string topic;
  std::uint64_t logged = 0;           // rows in `samples`
  std::uint64_t lost = 0;             // samples the log lacks: gaps + missed_at_start
  std::uint64_t missed_at_start = 0;  // first seq seen per writer (samples sent before we matched)
  std::uint64_t duplicates = 0;       // re-sent samples (seq already seen), not logged again
  std::uint64_t restarts = 0;         // a writer's seq went back to 0
  std::uint64_t writers = 0;          // distinct writer ids
  std::uint64_t gaps = 0;             // seq gaps between received samples, per writer
};

struct RunEnd {
  double end_wall_time = 0.0;  // Unix time [s]
  std::string stop_reason;     // "signal" | "terminal" | "timeout"
  std::vector<TopicStats> topics;
};

class LogStore {
 public:
  // Checks the path (parent directory exists and is writable; an existing file needs
  // `overwrite`), creates the file, the schema and the run row. Throws LogError naming the path.
  // With options.append: opens the existing log of run.run_id instead (LogError naming the file
  // when it is missing, not a grapple log of this schema, or another run's).
  LogStore(const std::string& path, const RunInfo& run, const StoreOptions& options);
  ~LogStore();  // closes without RunEnd if close() was not called (rows of the open batch kept)
  LogStore(const LogStore&) = delete;
  LogStore& operator=(const LogStore&) = delete;

  // Adds one sample to the open batch (opens one if none). `payload` is the sample's JSON.
  // [no copy: the prepared statement binds the caller's buffers; SQLite may allocate pages] Throws LogError.
  void append(std::string_view topic, const msg::Header& header, double receive_wall_time,
              std::string_view payload, double now_s);
  // One row of `seq_gaps`: `lost` samples between after_seq and next_seq.
  void recordGap(std::string_view topic, std::string_view writer_id, std::uint64_t after_seq,
                 std::uint64_t next_seq, double receive_wall_time, double now_s);
  // Commits the open batch if it is full or older than batch_s at monotonic time now_s.
  // Returns true if it committed.
  bool flushIfDue(double now_s);
  // Commits the open batch, if any.
  void flush();
  // flush, topic_stats, the run row's end fields, checkpoint, close. Idempotent.
  void close(const RunEnd& end);

  const std::string& path() const { return path_; }
  // The samples already in the log, per (topic, writer), and the samples its seq_gaps count
  // lost per topic (an appended log: its earlier logger's part).
  std::vector<LoggedWriter> logged() const;
  std::vector<std::pair<std::string, std::uint64_t>> lostByTopic() const;
  std::uint64_t rowsCommitted() const { return committed_; }
  std::uint64_t rowsPending() const { return pending_; }
  std::uint64_t commits() const { return commits_; }

 private:
  void exec(const char* sql);
  void create(const RunInfo& run);
  void reopen(const RunInfo& run);
  void begin(double now_s);
  [[noreturn]] void fail(std::string_view what) const;

  std::string path_;
  StoreOptions options_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  sqlite3_stmt* gap_ = nullptr;
  bool in_batch_ = false;
  double batch_start_s_ = 0.0;
  std::uint64_t pending_ = 0;
  std::uint64_t committed_ = 0;
  std::uint64_t commits_ = 0;
};

// The schema version stored in run.schema_version (bump on an incompatible change). 2: the
// grapple/contact_trace topic and its view (idl kSchemaVersion 2). 3: views generated from the
// message schema (every top-level field a column, the payload in every view, a step_state view).
inline constexpr int kSchemaVersion = 3;

}  // namespace grapple::logger_node

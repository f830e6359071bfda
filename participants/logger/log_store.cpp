#include "log_store.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "grapple/monitor/topic_table.hpp"

namespace grapple::logger_node {
namespace {

// Tables and index (docs/logger.md); the views come from the message schema (viewsSql).
constexpr const char* kSchema = R"sql(
CREATE TABLE run (
  run_id TEXT NOT NULL,
  vendor TEXT NOT NULL,
  domain INTEGER NOT NULL,
  scenario TEXT,
  topics TEXT NOT NULL,
  grapple_version TEXT NOT NULL,
  host TEXT NOT NULL,
  pid INTEGER NOT NULL,
  schema_version INTEGER NOT NULL,
  start_wall_time REAL NOT NULL,
  end_wall_time REAL,
  stop_reason TEXT,
  clean_shutdown INTEGER NOT NULL DEFAULT 0,
  samples_logged INTEGER,
  samples_lost INTEGER
);
CREATE TABLE samples (
  id INTEGER PRIMARY KEY,
  topic TEXT NOT NULL,
  writer_id TEXT NOT NULL,
  step INTEGER NOT NULL,
  sim_time_s REAL NOT NULL,
  seq INTEGER NOT NULL,
  receive_wall_time REAL NOT NULL,
  payload TEXT NOT NULL
);
CREATE INDEX samples_topic_step ON samples(topic, step);
CREATE TABLE sources (
  role TEXT NOT NULL,
  path TEXT NOT NULL,
  text TEXT NOT NULL
);
CREATE TABLE seq_gaps (
  topic TEXT NOT NULL,
  writer_id TEXT NOT NULL,
  after_seq INTEGER NOT NULL,
  next_seq INTEGER NOT NULL,
  lost INTEGER NOT NULL,
  receive_wall_time REAL NOT NULL
);
CREATE TABLE logger_restarts (
  pid INTEGER NOT NULL,
  host TEXT NOT NULL,
  restart_wall_time REAL NOT NULL,
  rows_before INTEGER NOT NULL
);
CREATE TABLE topic_stats (
  topic TEXT PRIMARY KEY,
  logged INTEGER NOT NULL,
  lost INTEGER NOT NULL,
  missed_at_start INTEGER NOT NULL,
  duplicates INTEGER NOT NULL,
  restarts INTEGER NOT NULL,
  writers INTEGER NOT NULL,
  gaps INTEGER NOT NULL
);
)sql";

// Per-topic views (docs/logger.md), generated from the message schema (grapple/bus/fields.hpp
// via monitor::fieldNames): the header's parts, then every top-level field of the topic's type
// as a column of its own name (json_extract of the payload: numbers and strings as values,
// arrays and structs as JSON text), a few components of nested fields under short names, and
// the payload. A field added to the schema is a column without an edit here.
struct Extra {
  std::string_view topic, column, path;
};
constexpr Extra kExtras[] = {
    {"grapple/robot_state", "base_wx_rad_s", "$.base_twist_I.angular_rad_s[0]"},
    {"grapple/robot_state", "base_wy_rad_s", "$.base_twist_I.angular_rad_s[1]"},
    {"grapple/robot_state", "base_wz_rad_s", "$.base_twist_I.angular_rad_s[2]"},
    {"grapple/robot_state", "ee_x_m", "$.ee_pose_I.position_m[0]"},
    {"grapple/robot_state", "ee_y_m", "$.ee_pose_I.position_m[1]"},
    {"grapple/robot_state", "ee_z_m", "$.ee_pose_I.position_m[2]"},
    {"grapple/target_state", "wx_rad_s", "$.twist_I.angular_rad_s[0]"},
    {"grapple/target_state", "wy_rad_s", "$.twist_I.angular_rad_s[1]"},
    {"grapple/target_state", "wz_rad_s", "$.twist_I.angular_rad_s[2]"},
};

std::string viewsSql() {
  std::string sql;
  for (const monitor::TopicEntry& t : monitor::topicTable()) {
    sql += "CREATE VIEW " + std::string(t.short_name) +
           " AS SELECT id, writer_id, step, sim_time_s, seq, receive_wall_time";
    for (std::string_view f : monitor::fieldNames(t.message_type)) {
      if (f == "header") continue;  // its parts are the samples table's columns
      sql += ",\n  json_extract(payload, '$." + std::string(f) + "') AS \"" + std::string(f) + "\"";
    }
    for (const Extra& e : kExtras)
      if (e.topic == t.name)
        sql += ",\n  json_extract(payload, '" + std::string(e.path) + "') AS \"" + std::string(e.column) + "\"";
    sql += ",\n  payload\n  FROM samples WHERE topic = '" + std::string(t.name) + "';\n";
  }
  return sql;
}

constexpr const char* kInsert =
    "INSERT INTO samples (topic, writer_id, step, sim_time_s, seq, receive_wall_time, payload) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)";
constexpr const char* kInsertGap =
    "INSERT INTO seq_gaps (topic, writer_id, after_seq, next_seq, lost, receive_wall_time) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6)";

std::string inQuotes(const std::string& path) { return "'" + path + "'"; }

// The checks that give a clear message before SQLite's generic "unable to open database file".
void checkPath(const std::string& path, bool overwrite) {
  namespace fs = std::filesystem;
  if (path.empty()) throw LogError("log file: empty path");
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    throw LogError("cannot create log file " + inQuotes(path) + ": directory " + inQuotes(dir.string()) +
                   " does not exist");
  }
  if (!fs::is_directory(dir, ec)) {
    throw LogError("cannot create log file " + inQuotes(path) + ": " + inQuotes(dir.string()) +
                   " is not a directory");
  }
  if (fs::is_directory(p, ec)) {
    throw LogError("cannot create log file " + inQuotes(path) + ": it is a directory");
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw LogError("cannot create log file " + inQuotes(path) + ": directory " + inQuotes(dir.string()) +
                   " is not writable (" + std::strerror(errno) + ")");
  }
  if (fs::exists(p, ec)) {
    if (!overwrite) {
      throw LogError("log file " + inQuotes(path) + " already exists (pass --overwrite to replace it)");
    }
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
      const fs::path f(path + suffix);
      if (fs::exists(f, ec) && !fs::remove(f, ec)) {
        throw LogError("cannot replace log file " + inQuotes(f.string()) + ": " + ec.message());
      }
    }
  }
}

}  // namespace

LogStore::LogStore(const std::string& path, const RunInfo& run, const StoreOptions& options)
    : path_(path), options_(options) {
  if (options.append && options.overwrite) throw LogError("log file " + inQuotes(path) + ": --append and --overwrite exclude each other");
  if (options.append) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
      throw LogError("--append: log file " + inQuotes(path) + " does not exist (or is not a file)");
  } else {
    checkPath(path, options.overwrite);
  }
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | (options.append ? 0 : SQLITE_OPEN_CREATE), nullptr) !=
      SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw LogError((options.append ? "cannot open log file " : "cannot create log file ") + inQuotes(path) + ": " + why);
  }
  try {
    if (options.append) reopen(run);
    else create(run);
    if (sqlite3_prepare_v2(db_, kInsert, -1, &insert_, nullptr) != SQLITE_OK) fail("prepare insert");
    if (sqlite3_prepare_v2(db_, kInsertGap, -1, &gap_, nullptr) != SQLITE_OK) fail("prepare gap insert");
  } catch (...) {
    sqlite3_finalize(insert_);
    sqlite3_finalize(gap_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

// An existing log of this run, continued: its WAL (a killed logger's) is recovered by SQLite on
// open; the restart is recorded.
void LogStore::reopen(const RunInfo& run) {
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=NORMAL");
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT run_id, schema_version FROM run", -1, &st, nullptr) != SQLITE_OK)
    fail("--append: not a grapple log (no run table)");
  std::string run_id;
  int version = -1;
  if (sqlite3_step(st) == SQLITE_ROW) {
    run_id = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    version = sqlite3_column_int(st, 1);
  }
  sqlite3_finalize(st);
  if (version < 0) fail("--append: the run table is empty");
  if (version != kSchemaVersion)
    throw LogError("--append: log file " + inQuotes(path_) + " has schema version " + std::to_string(version) +
                   ", this logger writes " + std::to_string(kSchemaVersion));
  if (run_id != run.run_id)
    throw LogError("--append: log file " + inQuotes(path_) + " is the log of run '" + run_id + "', not of run '" +
                   run.run_id + "'");
  exec("BEGIN");
  exec("CREATE TABLE IF NOT EXISTS logger_restarts (pid INTEGER NOT NULL, host TEXT NOT NULL, "
       "restart_wall_time REAL NOT NULL, rows_before INTEGER NOT NULL)");
  if (sqlite3_prepare_v2(db_,
                         "INSERT INTO logger_restarts (pid, host, restart_wall_time, rows_before) "
                         "SELECT ?1, ?2, ?3, COUNT(*) FROM samples",
                         -1, &st, nullptr) != SQLITE_OK)
    fail("prepare logger_restarts row");
  sqlite3_bind_int64(st, 1, run.pid);
  sqlite3_bind_text(st, 2, run.host.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_double(st, 3, run.start_wall_time);
  const int rc = sqlite3_step(st);
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE) fail("write logger_restarts row");
  exec("UPDATE run SET clean_shutdown = 0");
  exec("COMMIT");
}

std::vector<LoggedWriter> LogStore::logged() const {
  std::vector<LoggedWriter> out;
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT topic, writer_id, MIN(seq), MAX(seq), COUNT(*) FROM samples GROUP BY topic, writer_id",
                         -1, &st, nullptr) != SQLITE_OK)
    fail("read logged writers");
  while (sqlite3_step(st) == SQLITE_ROW) {
    LoggedWriter w;
    w.topic = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    w.writer_id = reinterpret_cast<const char*>(sqlite3_column_text(st, 1));
    w.first_seq = static_cast<std::uint64_t>(sqlite3_column_int64(st, 2));
    w.last_seq = static_cast<std::uint64_t>(sqlite3_column_int64(st, 3));
    w.rows = static_cast<std::uint64_t>(sqlite3_column_int64(st, 4));
    out.push_back(std::move(w));
  }
  sqlite3_finalize(st);
  return out;
}

std::vector<std::pair<std::string, std::uint64_t>> LogStore::lostByTopic() const {
  std::vector<std::pair<std::string, std::uint64_t>> out;
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT topic, SUM(lost) FROM seq_gaps GROUP BY topic", -1, &st, nullptr) != SQLITE_OK)
    fail("read seq gaps");
  while (sqlite3_step(st) == SQLITE_ROW)
    out.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)),
                     static_cast<std::uint64_t>(sqlite3_column_int64(st, 1)));
  sqlite3_finalize(st);
  return out;
}

void LogStore::create(const RunInfo& run) {
  {
    exec("PRAGMA page_size=16384");  // 2 kB rows: 1.7x the insert rate of the 4 kB default (bench)
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");
    exec("BEGIN");
    exec(kSchema);
    exec(viewsSql().c_str());
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db_,
                           "INSERT INTO run (run_id, vendor, domain, scenario, topics, grapple_version, "
                           "host, pid, schema_version, start_wall_time) VALUES (?,?,?,?,?,?,?,?,?,?)",
                           -1, &st, nullptr) != SQLITE_OK) {
      fail("prepare run row");
    }
    sqlite3_bind_text(st, 1, run.run_id.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 2, run.vendor.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int(st, 3, run.domain);
    if (run.scenario.empty()) {
      sqlite3_bind_null(st, 4);
    } else {
      sqlite3_bind_text(st, 4, run.scenario.c_str(), -1, SQLITE_TRANSIENT);
    }
    sqlite3_bind_text(st, 5, run.topics.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 6, run.grapple_version.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 7, run.host.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(st, 8, run.pid);
    sqlite3_bind_int(st, 9, kSchemaVersion);
    sqlite3_bind_double(st, 10, run.start_wall_time);
    const int rc = sqlite3_step(st);
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) fail("write run row");
    for (const RunInfo::Source& src : run.sources) {
      if (sqlite3_prepare_v2(db_, "INSERT INTO sources (role, path, text) VALUES (?1, ?2, ?3)", -1, &st, nullptr) !=
          SQLITE_OK)
        fail("prepare sources row");
      sqlite3_bind_text(st, 1, src.role.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(st, 2, src.path.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(st, 3, src.text.c_str(), -1, SQLITE_TRANSIENT);
      const int src_rc = sqlite3_step(st);
      sqlite3_finalize(st);
      if (src_rc != SQLITE_DONE) fail("write sources row");
    }
    exec("COMMIT");
  }
}

LogStore::~LogStore() {
  if (db_ == nullptr) return;
  if (in_batch_) sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_finalize(insert_);
  sqlite3_finalize(gap_);
  sqlite3_close(db_);
}

void LogStore::fail(std::string_view what) const {
  throw LogError("log file " + inQuotes(path_) + ": " + std::string(what) + ": " +
                 (db_ ? sqlite3_errmsg(db_) : "closed"));
}

void LogStore::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : "unknown error";
    sqlite3_free(err);
    throw LogError("log file " + inQuotes(path_) + ": " + why);
  }
}

void LogStore::begin(double now_s) {
  if (in_batch_) return;
  exec("BEGIN");
  in_batch_ = true;
  batch_start_s_ = now_s;
}

void LogStore::append(std::string_view topic, const msg::Header& h, double receive_wall_time,
                      std::string_view payload, double now_s) {
  begin(now_s);
  // SQLITE_STATIC: the statement is stepped and reset before the caller's buffers change.
  sqlite3_bind_text(insert_, 1, topic.data(), static_cast<int>(topic.size()), SQLITE_STATIC);
  sqlite3_bind_text(insert_, 2, h.writer_id.data(), static_cast<int>(h.writer_id.size()), SQLITE_STATIC);
  sqlite3_bind_int64(insert_, 3, static_cast<sqlite3_int64>(h.step));
  sqlite3_bind_double(insert_, 4, h.sim_time_s);
  sqlite3_bind_int64(insert_, 5, static_cast<sqlite3_int64>(h.seq));
  sqlite3_bind_double(insert_, 6, receive_wall_time);
  sqlite3_bind_text(insert_, 7, payload.data(), static_cast<int>(payload.size()), SQLITE_STATIC);
  const int rc = sqlite3_step(insert_);
  sqlite3_reset(insert_);
  if (rc != SQLITE_DONE) fail("insert sample");
  ++pending_;
  if (pending_ >= options_.batch_rows) flush();
}

void LogStore::recordGap(std::string_view topic, std::string_view writer_id, std::uint64_t after_seq,
                         std::uint64_t next_seq, double receive_wall_time, double now_s) {
  begin(now_s);
  sqlite3_bind_text(gap_, 1, topic.data(), static_cast<int>(topic.size()), SQLITE_STATIC);
  sqlite3_bind_text(gap_, 2, writer_id.data(), static_cast<int>(writer_id.size()), SQLITE_STATIC);
  sqlite3_bind_int64(gap_, 3, static_cast<sqlite3_int64>(after_seq));
  sqlite3_bind_int64(gap_, 4, static_cast<sqlite3_int64>(next_seq));
  sqlite3_bind_int64(gap_, 5, static_cast<sqlite3_int64>(next_seq - after_seq - 1));
  sqlite3_bind_double(gap_, 6, receive_wall_time);
  const int rc = sqlite3_step(gap_);
  sqlite3_reset(gap_);
  if (rc != SQLITE_DONE) fail("insert seq gap");
}

bool LogStore::flushIfDue(double now_s) {
  if (!in_batch_) return false;
  if (pending_ < options_.batch_rows && now_s - batch_start_s_ < options_.batch_s) return false;
  flush();
  return true;
}

void LogStore::flush() {
  if (!in_batch_) return;
  exec("COMMIT");
  in_batch_ = false;
  committed_ += pending_;
  pending_ = 0;
  ++commits_;
}

void LogStore::close(const RunEnd& end) {
  if (db_ == nullptr) return;
  flush();
  exec("BEGIN");
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db_,
                         "INSERT OR REPLACE INTO topic_stats (topic, logged, lost, missed_at_start, "
                         "duplicates, restarts, writers, gaps) VALUES (?,?,?,?,?,?,?,?)",
                         -1, &st, nullptr) != SQLITE_OK) {
    fail("prepare topic_stats");
  }
  std::uint64_t logged = 0, lost = 0;
  for (const TopicStats& t : end.topics) {
    sqlite3_bind_text(st, 1, t.topic.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(st, 2, static_cast<sqlite3_int64>(t.logged));
    sqlite3_bind_int64(st, 3, static_cast<sqlite3_int64>(t.lost));
    sqlite3_bind_int64(st, 4, static_cast<sqlite3_int64>(t.missed_at_start));
    sqlite3_bind_int64(st, 5, static_cast<sqlite3_int64>(t.duplicates));
    sqlite3_bind_int64(st, 6, static_cast<sqlite3_int64>(t.restarts));
    sqlite3_bind_int64(st, 7, static_cast<sqlite3_int64>(t.writers));
    sqlite3_bind_int64(st, 8, static_cast<sqlite3_int64>(t.gaps));
    const int rc = sqlite3_step(st);
    sqlite3_reset(st);
    if (rc != SQLITE_DONE) {
      sqlite3_finalize(st);
      fail("write topic_stats");
    }
    logged += t.logged;
    lost += t.lost;
  }
  sqlite3_finalize(st);
  if (sqlite3_prepare_v2(db_,
                         "UPDATE run SET end_wall_time = ?, stop_reason = ?, clean_shutdown = 1, "
                         "samples_logged = ?, samples_lost = ?",
                         -1, &st, nullptr) != SQLITE_OK) {
    fail("prepare run end");
  }
  sqlite3_bind_double(st, 1, end.end_wall_time);
  sqlite3_bind_text(st, 2, end.stop_reason.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(st, 3, static_cast<sqlite3_int64>(logged));
  sqlite3_bind_int64(st, 4, static_cast<sqlite3_int64>(lost));
  const int rc = sqlite3_step(st);
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE) fail("write run end");
  exec("COMMIT");
  sqlite3_finalize(insert_);
  sqlite3_finalize(gap_);
  insert_ = gap_ = nullptr;
  // The last connection closing checkpoints the WAL into the file and removes -wal/-shm.
  if (sqlite3_close(db_) != SQLITE_OK) fail("close");
  db_ = nullptr;
}

}  // namespace grapple::logger_node

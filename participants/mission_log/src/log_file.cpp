#include "grapple/mission_log/log_file.hpp"

#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

namespace grapple::mission_log {
namespace {

struct Stmt {
  sqlite3_stmt* s = nullptr;
  ~Stmt() { sqlite3_finalize(s); }
};

std::string text(sqlite3_stmt* s, int col) {
  const unsigned char* t = sqlite3_column_text(s, col);
  return t ? reinterpret_cast<const char*>(t) : std::string();
}
std::optional<double> optReal(sqlite3_stmt* s, int col) {
  if (sqlite3_column_type(s, col) == SQLITE_NULL) return std::nullopt;
  return sqlite3_column_double(s, col);
}
std::optional<long long> optInt(sqlite3_stmt* s, int col) {
  if (sqlite3_column_type(s, col) == SQLITE_NULL) return std::nullopt;
  return sqlite3_column_int64(s, col);
}

}  // namespace

LogFile::LogFile(const std::string& path) : path_(path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw LogFileError(fmt::format("log {}: no such file", path));
  if (!S_ISREG(st.st_mode)) throw LogFileError(fmt::format("log {}: not a regular file", path));
  if (st.st_size == 0) throw LogFileError(fmt::format("log {}: empty file, not a grapple log", path));
  // Nothing here writes. A writable file is still opened read-write: the logs are in WAL mode,
  // and only a read-write connection removes the -wal and -shm files when it closes (a
  // read-only one leaves them beside the log).
  const int flags = ::access(path.c_str(), W_OK) == 0 ? SQLITE_OPEN_READWRITE : SQLITE_OPEN_READONLY;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) fail("cannot open");
  sqlite3_busy_timeout(db_, 2000);
  // The first read tells SQLite from anything else (SQLITE_NOTADB) and a cut-off file
  // (SQLITE_CORRUPT: "database disk image is malformed").
  if (!hasTable("run") || !hasTable("samples"))
    throw LogFileError(fmt::format("log {}: an SQLite file but not a grapple log (no run and samples tables)", path));
  {
    Stmt q;
    if (sqlite3_prepare_v2(db_,
                           "SELECT run_id, vendor, domain, scenario, topics, grapple_version, host, schema_version, "
                           "start_wall_time, end_wall_time, stop_reason, clean_shutdown, samples_logged, samples_lost "
                           "FROM run LIMIT 1",
                           -1, &q.s, nullptr) != SQLITE_OK)
      fail("not a grapple log (run table)");
    const int rc = sqlite3_step(q.s);
    if (rc != SQLITE_ROW) {
      if (rc == SQLITE_DONE) throw LogFileError(fmt::format("log {}: not a grapple log (empty run table)", path));
      fail("reading the run table");
    }
    run_.run_id = text(q.s, 0);
    run_.vendor = text(q.s, 1);
    run_.domain = sqlite3_column_int(q.s, 2);
    run_.scenario_path = text(q.s, 3);
    run_.topics = text(q.s, 4);
    run_.grapple_version = text(q.s, 5);
    run_.host = text(q.s, 6);
    run_.schema_version = sqlite3_column_int(q.s, 7);
    run_.start_wall_time = sqlite3_column_double(q.s, 8);
    run_.end_wall_time = optReal(q.s, 9);
    run_.stop_reason = text(q.s, 10);
    run_.clean_shutdown = sqlite3_column_int(q.s, 11) != 0;
    run_.samples_logged = optInt(q.s, 12);
    run_.samples_lost = optInt(q.s, 13);
  }
  if (hasTable("sources")) {
    Stmt q;
    if (sqlite3_prepare_v2(db_, "SELECT role, path, text FROM sources", -1, &q.s, nullptr) != SQLITE_OK)
      fail("reading the sources table");
    int rc;
    while ((rc = sqlite3_step(q.s)) == SQLITE_ROW) {
      const std::string role = text(q.s, 0);
      if (role == "scenario") {
        scenario_source_path_ = text(q.s, 1);
        scenario_text_ = text(q.s, 2);
      } else if (role == "robot") {
        robot_urdf_source_path_ = text(q.s, 1);
        robot_urdf_text_ = text(q.s, 2);
      }
    }
    if (rc != SQLITE_DONE) fail("reading the sources table");
  }
  if (hasTable("summary")) {
    Stmt q;
    if (sqlite3_prepare_v2(db_, "SELECT json FROM summary ORDER BY rowid DESC LIMIT 1", -1, &q.s, nullptr) !=
        SQLITE_OK)
      fail("reading the summary table");
    const int rc = sqlite3_step(q.s);
    if (rc == SQLITE_ROW) summary_json_ = text(q.s, 0);
    else if (rc != SQLITE_DONE) fail("reading the summary table");
  }
}

LogFile::~LogFile() { sqlite3_close(db_); }

void LogFile::fail(const std::string& what) const {
  throw LogFileError(fmt::format("log {}: {}: {}", path_, what, db_ ? sqlite3_errmsg(db_) : "out of memory"));
}

bool LogFile::hasTable(const char* name) const {
  Stmt q;
  if (sqlite3_prepare_v2(db_, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?1", -1, &q.s, nullptr) !=
      SQLITE_OK) {
    const int code = sqlite3_errcode(db_);
    if (code == SQLITE_NOTADB) throw LogFileError(fmt::format("log {}: not an SQLite file, not a grapple log", path_));
    if (code == SQLITE_CORRUPT)
      throw LogFileError(fmt::format("log {}: truncated or damaged ({})", path_, sqlite3_errmsg(db_)));
    fail("cannot read");
  }
  sqlite3_bind_text(q.s, 1, name, -1, SQLITE_STATIC);
  const int rc = sqlite3_step(q.s);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  if (rc == SQLITE_NOTADB) throw LogFileError(fmt::format("log {}: not an SQLite file, not a grapple log", path_));
  if (rc == SQLITE_CORRUPT)
    throw LogFileError(fmt::format("log {}: truncated or damaged ({})", path_, sqlite3_errmsg(db_)));
  fail("cannot read");
}

void LogFile::forEachSample(const std::vector<std::string_view>& topics,
                            const std::function<void(const SampleRow&)>& f) const {
  std::string sql = "SELECT id, topic, writer_id, step, sim_time_s, payload, receive_wall_time FROM samples";
  if (!topics.empty()) {
    sql += " WHERE topic IN (";
    for (std::size_t i = 0; i < topics.size(); ++i) sql += (i ? ",?" : "?") + std::to_string(i + 1);
    sql += ")";
  }
  sql += " ORDER BY id";
  Stmt q;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &q.s, nullptr) != SQLITE_OK) fail("reading samples");
  for (std::size_t i = 0; i < topics.size(); ++i)
    sqlite3_bind_text(q.s, static_cast<int>(i + 1), topics[i].data(), static_cast<int>(topics[i].size()),
                      SQLITE_STATIC);
  int rc;
  SampleRow row;
  while ((rc = sqlite3_step(q.s)) == SQLITE_ROW) {
    row.id = sqlite3_column_int64(q.s, 0);
    const auto sv = [&](int c) {
      const unsigned char* t = sqlite3_column_text(q.s, c);
      return t ? std::string_view(reinterpret_cast<const char*>(t), sqlite3_column_bytes(q.s, c)) : std::string_view();
    };
    row.topic = sv(1);
    row.writer_id = sv(2);
    row.step = static_cast<unsigned long long>(sqlite3_column_int64(q.s, 3));
    row.sim_time_s = sqlite3_column_double(q.s, 4);
    row.payload = sv(5);
    row.receive_wall_time = sqlite3_column_double(q.s, 6);
    f(row);
  }
  if (rc == SQLITE_CORRUPT)
    throw LogFileError(fmt::format("log {}: truncated or damaged ({})", path_, sqlite3_errmsg(db_)));
  if (rc != SQLITE_DONE) fail("reading samples");
}

long long LogFile::count(std::string_view topic) const {
  Stmt q;
  if (sqlite3_prepare_v2(db_, "SELECT count(*) FROM samples WHERE topic = ?1", -1, &q.s, nullptr) != SQLITE_OK)
    fail("counting samples");
  sqlite3_bind_text(q.s, 1, topic.data(), static_cast<int>(topic.size()), SQLITE_STATIC);
  if (sqlite3_step(q.s) != SQLITE_ROW) fail("counting samples");
  return sqlite3_column_int64(q.s, 0);
}

std::vector<StepGap> LogFile::stepGaps(std::string_view topic, std::optional<unsigned long long> steps_run) const {
  Stmt q;
  if (sqlite3_prepare_v2(db_,
                         "SELECT writer_id, prev + 1, step - 1 FROM (SELECT writer_id, step, LAG(step) OVER "
                         "(PARTITION BY writer_id ORDER BY step) AS prev FROM samples WHERE topic = ?1) "
                         "WHERE prev IS NOT NULL AND step > prev + 1 ORDER BY prev",
                         -1, &q.s, nullptr) != SQLITE_OK)
    fail("finding step gaps");
  sqlite3_bind_text(q.s, 1, topic.data(), static_cast<int>(topic.size()), SQLITE_STATIC);
  std::vector<StepGap> out;
  while (sqlite3_step(q.s) == SQLITE_ROW)
    out.push_back({reinterpret_cast<const char*>(sqlite3_column_text(q.s, 0)),
                   static_cast<unsigned long long>(sqlite3_column_int64(q.s, 1)),
                   static_cast<unsigned long long>(sqlite3_column_int64(q.s, 2))});
  if (!steps_run) return out;
  Stmt last;
  if (sqlite3_prepare_v2(db_, "SELECT writer_id, step FROM samples WHERE topic = ?1 ORDER BY step DESC LIMIT 1", -1,
                         &last.s, nullptr) != SQLITE_OK)
    fail("finding the last step");
  sqlite3_bind_text(last.s, 1, topic.data(), static_cast<int>(topic.size()), SQLITE_STATIC);
  const bool any = sqlite3_step(last.s) == SQLITE_ROW;
  const unsigned long long first_missing = any ? static_cast<unsigned long long>(sqlite3_column_int64(last.s, 1)) + 1 : 0;
  if (*steps_run > first_missing)
    out.push_back({any ? reinterpret_cast<const char*>(sqlite3_column_text(last.s, 0)) : "", first_missing,
                   *steps_run - 1, true});
  return out;
}

void LogFile::writeSummary(const std::string& path, const std::string& summary_json) {
  sqlite3* db = nullptr;
  const auto bad = [&](const char* what) {
    const std::string why = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw LogFileError(fmt::format("log {}: {}: {}", path, what, why));
  };
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) bad("cannot open for the summary");
  sqlite3_busy_timeout(db, 2000);
  char* err = nullptr;
  if (sqlite3_exec(db,
                   "CREATE TABLE IF NOT EXISTS summary (json TEXT NOT NULL, written_wall_time REAL NOT NULL);"
                   "DELETE FROM summary;",
                   nullptr, nullptr, &err) != SQLITE_OK) {
    sqlite3_free(err);
    bad("writing the summary table");
  }
  Stmt q;
  if (sqlite3_prepare_v2(db, "INSERT INTO summary (json, written_wall_time) VALUES (?1, (julianday('now') - 2440587.5) * 86400.0)", -1,
                         &q.s, nullptr) != SQLITE_OK)
    bad("writing the summary table");
  sqlite3_bind_text(q.s, 1, summary_json.c_str(), -1, SQLITE_STATIC);
  if (sqlite3_step(q.s) != SQLITE_DONE) bad("writing the summary table");
  sqlite3_finalize(q.s);
  q.s = nullptr;
  sqlite3_close(db);
}

}  // namespace grapple::mission_log

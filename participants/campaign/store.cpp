// A campaign's SQLite file: store.hpp.
#include "store.hpp"

#include <fmt/core.h>

namespace grapple::campaign {
namespace {

// A prepared statement, finalized on scope exit.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK)
      throw CampaignError(fmt::format("campaign store: {}: {}", sql, sqlite3_errmsg(db)));
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& bind(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Stmt& bind(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Stmt& bindNull(int i) {
    sqlite3_bind_null(s_, i);
    return *this;
  }
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) throw CampaignError(fmt::format("campaign store: {}", sqlite3_errmsg(db_)));
    return false;
  }
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  std::string text(int i) const {
    const unsigned char* t = sqlite3_column_text(s_, i);
    return t != nullptr ? reinterpret_cast<const char*>(t) : "";
  }
  double real(int i) const { return sqlite3_column_double(s_, i); }
  std::int64_t integer(int i) const { return sqlite3_column_int64(s_, i); }
  bool null(int i) const { return sqlite3_column_type(s_, i) == SQLITE_NULL; }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

// Every numeric value of a summary, vectors by component ("max_abs_ee_torque_nm[2]"); nested
// objects (the controller's own figures, compute times) by dotted name.
void flatten(const nlohmann::json& j, const std::string& prefix, std::vector<std::pair<std::string, double>>& out) {
  if (j.is_number()) out.emplace_back(prefix, j.get<double>());
  else if (j.is_boolean()) out.emplace_back(prefix, j.get<bool>() ? 1.0 : 0.0);
  else if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i) flatten(j[i], fmt::format("{}[{}]", prefix, i), out);
  else if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
}

}  // namespace

Store::Store(const std::string& path, const Campaign& c, const std::string& mode) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string why = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw CampaignError(fmt::format("{}: cannot open the campaign store: {}", path, why));
  }
  sqlite3_busy_timeout(db_, 10000);
  exec("PRAGMA journal_mode=WAL");
  exec("CREATE TABLE IF NOT EXISTS campaign (name TEXT, file TEXT, text TEXT, scenario TEXT, runs INTEGER, seed INTEGER, "
       "mode TEXT, created TEXT DEFAULT CURRENT_TIMESTAMP, scenario_text TEXT)");
  exec("CREATE TABLE IF NOT EXISTS runs (run INTEGER PRIMARY KEY, outcome TEXT, passed INTEGER, broken TEXT, "
       "wall_time_s REAL, exit_code INTEGER, scenario TEXT, command TEXT, summary TEXT)");
  exec("CREATE TABLE IF NOT EXISTS run_values (run INTEGER, key TEXT, value REAL, text TEXT, PRIMARY KEY (run, key))");
  exec("CREATE TABLE IF NOT EXISTS run_summary (run INTEGER, key TEXT, value REAL, PRIMARY KEY (run, key))");
  // The base scenario's text too: runs of one store must come from the same scenario (a merged
  // store's first part gives none to compare).
  const std::string& scenario_text = c.scenario_text;
  Stmt q(db_, "SELECT file, text, scenario, scenario_text FROM campaign");
  if (q.step()) {
    if (q.text(1) != c.text)
      throw CampaignError(fmt::format("{} holds the results of campaign file {} as it was then; {} differs (give "
                                      "another --out, or restore that file)", path, q.text(0), c.file));
    if (!scenario_text.empty() && !q.text(3).empty() && q.text(3) != scenario_text)
      throw CampaignError(fmt::format("{} holds runs of scenario {} as it was then; that file has changed since (give "
                                      "another --out, or restore it)", path, q.text(2)));
    return;
  }
  Stmt ins(db_, "INSERT INTO campaign (name, file, text, scenario, runs, seed, mode, scenario_text) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  ins.bind(1, c.name).bind(2, c.file).bind(3, c.text).bind(4, c.scenario);
  ins.bind(5, static_cast<std::int64_t>(c.runs)).bind(6, static_cast<std::int64_t>(c.seed)).bind(7, mode);
  ins.bind(8, scenario_text);
  ins.step();
}

Store::~Store() { sqlite3_close(db_); }

Campaign Store::recorded(const std::string& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    throw CampaignError(fmt::format("{}: cannot open the campaign store", path));
  }
  Campaign c;
  try {
    Stmt q(db, "SELECT name, file, text, scenario, runs, seed, scenario_text FROM campaign");
    if (!q.step()) throw CampaignError(fmt::format("{}: not a campaign store (no campaign recorded)", path));
    c.name = q.text(0);
    c.file = q.text(1);
    c.text = q.text(2);
    c.scenario = q.text(3);
    c.runs = static_cast<std::uint64_t>(q.integer(4));
    c.seed = static_cast<std::uint64_t>(q.integer(5));
    c.scenario_text = q.text(6);
  } catch (const CampaignError& e) {
    sqlite3_close(db);
    if (std::string(e.what()).find(path) == std::string::npos)
      throw CampaignError(fmt::format("{}: not a campaign store: {}", path, e.what()));
    throw;
  }
  sqlite3_close(db);
  return c;
}

std::size_t Store::merge(const std::string& into, const std::vector<std::string>& parts) {
  if (parts.empty()) throw CampaignError("merge: no campaign stores to merge");
  const Campaign first = recorded(parts.front());
  Store target(into, first, "merged");
  std::size_t taken = 0;
  for (const std::string& part : parts) {
    const Campaign c = recorded(part);
    if (c.text != first.text)
      throw CampaignError(fmt::format("merge: {} holds campaign file {} as another text than {} ({}): not one campaign",
                                      part, c.file, parts.front(), first.file));
    if (c.scenario_text != first.scenario_text)
      throw CampaignError(fmt::format("merge: {} ran scenario {} as another text than {}: not one campaign", part,
                                      c.scenario, parts.front()));
    std::string quoted;
    for (char ch : part) quoted += ch == '\'' ? std::string("''") : std::string(1, ch);
    target.exec(fmt::format("ATTACH DATABASE '{}' AS part", quoted));
    try {
      target.exec("BEGIN IMMEDIATE");
      Stmt n(target.db_, "SELECT count(*) FROM part.runs");
      n.step();
      taken += static_cast<std::size_t>(n.integer(0));
      for (const char* t : {"runs", "run_values", "run_summary"}) {
        target.exec(fmt::format("DELETE FROM main.{0} WHERE run IN (SELECT run FROM part.runs)", t));
        target.exec(fmt::format("INSERT INTO main.{0} SELECT * FROM part.{0}", t));
      }
      target.exec("COMMIT");
    } catch (...) {
      target.exec("ROLLBACK");
      target.exec("DETACH DATABASE part");
      throw;
    }
    target.exec("DETACH DATABASE part");
  }
  return taken;
}

void Store::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err != nullptr ? err : "?";
    sqlite3_free(err);
    throw CampaignError(fmt::format("{}: {}: {}", path_, sql, why));
  }
}

std::set<std::uint64_t> Store::finishedRuns() const {
  std::set<std::uint64_t> out;
  Stmt q(db_, "SELECT run FROM runs");
  while (q.step()) out.insert(static_cast<std::uint64_t>(q.integer(0)));
  return out;
}

void Store::record(const RunRecord& r) {
  exec("BEGIN IMMEDIATE");
  try {
    const auto run = static_cast<std::int64_t>(r.run);
    for (const char* t : {"runs", "run_values", "run_summary"}) {
      Stmt del(db_, fmt::format("DELETE FROM {} WHERE run = ?", t).c_str());
      del.bind(1, run).step();
    }
    std::string broken;
    for (const std::string& b : r.broken) broken += (broken.empty() ? "" : "; ") + b;
    Stmt ins(db_, "INSERT INTO runs VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
    ins.bind(1, run).bind(2, r.outcome).bind(3, static_cast<std::int64_t>(r.passed ? 1 : 0)).bind(4, broken);
    ins.bind(5, r.wall_time_s).bind(6, static_cast<std::int64_t>(r.exit_code)).bind(7, r.scenario).bind(8, r.command);
    if (r.summary.is_null()) ins.bindNull(9);
    else ins.bind(9, r.summary.dump());
    ins.step();
    Stmt val(db_, "INSERT INTO run_values VALUES (?, ?, ?, ?)");
    for (const Value& v : r.values) {
      val.bind(1, run).bind(2, v.key);
      if (v.number) val.bind(3, *v.number);
      else val.bindNull(3);
      val.bind(4, v.text).step();
      val.reset();
    }
    std::vector<std::pair<std::string, double>> flat;
    if (r.summary.is_object()) flatten(r.summary, "", flat);
    Stmt sum(db_, "INSERT OR REPLACE INTO run_summary VALUES (?, ?, ?)");
    for (const auto& [k, x] : flat) {
      sum.bind(1, run).bind(2, k).bind(3, x).step();
      sum.reset();
    }
    exec("COMMIT");
  } catch (...) {
    exec("ROLLBACK");
    throw;
  }
}

std::vector<RunRecord> Store::all() const {
  std::vector<RunRecord> out;
  Stmt q(db_, "SELECT run, outcome, passed, broken, wall_time_s, exit_code, scenario, command, summary FROM runs ORDER BY run");
  while (q.step()) {
    RunRecord r;
    r.run = static_cast<std::uint64_t>(q.integer(0));
    r.outcome = q.text(1);
    r.passed = q.integer(2) != 0;
    for (std::string rest = q.text(3); !rest.empty();) {  // "a; b; c" as recorded
      const std::size_t cut = rest.find("; ");
      r.broken.push_back(rest.substr(0, cut));
      rest = cut == std::string::npos ? "" : rest.substr(cut + 2);
    }
    r.wall_time_s = q.real(4);
    r.exit_code = static_cast<int>(q.integer(5));
    r.scenario = q.text(6);
    r.command = q.text(7);
    r.summary = q.null(8) ? nlohmann::json(nullptr) : nlohmann::json::parse(q.text(8), nullptr, false);
    Stmt v(db_, "SELECT key, value, text FROM run_values WHERE run = ?");
    v.bind(1, static_cast<std::int64_t>(r.run));
    while (v.step()) {
      Value x;
      x.key = v.text(0);
      if (!v.null(1)) x.number = v.real(1);
      x.text = v.text(2);
      r.values.push_back(std::move(x));
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace grapple::campaign

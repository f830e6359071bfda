// The logger's SQLite store and seq accounting, without DDS: schema and views, batching and the
// crash bound (a child process that dies without closing), path errors, seq verdicts.
#include <gtest/gtest.h>

#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "grapple/monitor/json.hpp"
#include "grapple/monitor/topic_table.hpp"
#include "grapple/test_support/idl_schema.hpp"
#include "log_store.hpp"
#include "log_db.hpp"
#include "samples.hpp"
#include "seq_tracker.hpp"

namespace {

namespace ln = grapple::logger_node;
namespace lt = grapple::logger_test;
namespace fs = std::filesystem;
using grapple::monitor::Json;

fs::path tempDir() { return fs::path(::testing::TempDir()) / ("grapple-logger-" + std::to_string(getpid())); }

// Removes this process's temp folder at the end unless a test failed (kept for a look then).
class TempCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (!::testing::UnitTest::GetInstance()->Failed()) fs::remove_all(tempDir());
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new TempCleanup);

std::string tempPath(const std::string& name) {
  const fs::path dir = tempDir();
  fs::create_directories(dir);
  const fs::path p = dir / (::testing::UnitTest::GetInstance()->current_test_info()->name() + name);
  for (const char* s : {"", "-wal", "-shm"}) fs::remove(p.string() + s);
  return p.string();
}

ln::RunInfo info() {
  ln::RunInfo r;
  r.run_id = "unit";
  r.vendor = "cyclonedds";
  r.topics = "grapple/robot_state";
  r.grapple_version = "test";
  r.host = "here";
  r.start_wall_time = 1.0;
  return r;
}

using grapple::logger_test::Db;

void appendRobot(ln::LogStore& store, std::uint64_t k, double now_s) {
  const auto s = lt::makeSample<grapple::msg::RobotState>(k, k, "w");
  store.append("grapple/robot_state", s.header, 100.0 + k, grapple::monitor::toJson(s).dump(), now_s);
}

TEST(LogStore, RowsRoundTripThroughTheFileAndTheViews) {
  const std::string path = tempPath(".sqlite");
  {
    ln::LogStore store(path, info(), {});
    for (std::uint64_t k = 0; k < 50; ++k) appendRobot(store, k, 0.0);
    store.close({.end_wall_time = 2.0, .stop_reason = "signal",
                 .topics = {{.topic = "grapple/robot_state", .logged = 50, .lost = 3, .missed_at_start = 1,
                             .duplicates = 0, .restarts = 0, .writers = 1, .gaps = 2}}});
  }
  EXPECT_FALSE(fs::exists(path + "-wal")) << "closed file keeps its WAL";
  Db db(path);
  EXPECT_EQ(db.scalar("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(db.scalar("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(db.count("SELECT count(*) FROM samples"), 50);
  EXPECT_EQ(db.count("SELECT count(*) FROM robot_state"), 50);
  EXPECT_EQ(db.scalar("SELECT run_id || ',' || clean_shutdown || ',' || samples_logged || ',' || samples_lost || "
                      "',' || stop_reason || ',' || schema_version FROM run"),
            "unit,1,50,3,signal," + std::to_string(ln::kSchemaVersion));
  EXPECT_EQ(db.scalar("SELECT missed_at_start || ',' || gaps FROM topic_stats"), "1,2");
  for (std::uint64_t k : {0u, 17u, 49u}) {
    SCOPED_TRACE(k);
    const auto sent = lt::makeSample<grapple::msg::RobotState>(k, k, "w");
    const std::string where = " FROM samples WHERE step = " + std::to_string(k);
    const Json j = Json::parse(db.scalar("SELECT payload" + where));
    EXPECT_EQ(grapple::monitor::fromJsonAs<grapple::msg::RobotState>(j, "robot_state"), sent);
    EXPECT_EQ(db.count("SELECT seq" + where), static_cast<long>(k));
    EXPECT_EQ(db.scalar("SELECT writer_id" + where), "w");
    EXPECT_EQ(db.real("SELECT receive_wall_time" + where), 100.0 + k);
    EXPECT_EQ(db.real("SELECT sim_time_s" + where), sent.header.sim_time_s);
    // The view's column is json_extract of the payload: the same double.
    EXPECT_EQ(db.real("SELECT base_wy_rad_s FROM robot_state WHERE step = " + std::to_string(k)),
              sent.base_twist_I.angular_rad_s[1]);
  }
  // The (topic, step) index is what a per-topic range query uses.
  EXPECT_NE(db.all("EXPLAIN QUERY PLAN SELECT * FROM samples WHERE topic = 'grapple/robot_state' AND step > 3")
                .find("samples_topic_step"),
            std::string::npos);
}

// The contact_trace view: the episode's columns, and the sub-step series through
// json_extract / json_each on the payload (what a report reads: the peak of '$.force_N').
TEST(LogStore, ContactTraceViewHasTheEpisodeColumnsAndThePayload) {
  const std::string path = tempPath(".sqlite");
  const auto sent = lt::makeSample<grapple::msg::ContactTrace>(2, 0, "plant");
  ASSERT_EQ(sent.force_N.size(), 120u);
  {
    ln::LogStore store(path, info(), {});
    store.append("grapple/contact_trace", sent.header, 100.0, grapple::monitor::toJson(sent).dump(), 0.0);
    store.close({.end_wall_time = 2.0, .stop_reason = "signal", .topics = {}});
  }
  Db db(path);
  EXPECT_EQ(db.scalar("SELECT contact_id || ',' || ended_by_latch || ',' || truncated FROM contact_trace"), "3,1,0");
  EXPECT_EQ(db.real("SELECT start_time_s FROM contact_trace"), sent.start_time_s);
  EXPECT_EQ(db.real("SELECT end_time_s FROM contact_trace"), sent.end_time_s);
  EXPECT_EQ(db.count("SELECT json_array_length(payload, '$.force_N') FROM contact_trace"), 120);
  EXPECT_EQ(db.real("SELECT max(value) FROM contact_trace, json_each(contact_trace.payload, '$.force_N')"),
            *std::max_element(sent.force_N.begin(), sent.force_N.end()));
  EXPECT_EQ(grapple::monitor::fromJsonAs<grapple::msg::ContactTrace>(
                Json::parse(db.scalar("SELECT payload FROM contact_trace")), "contact_trace"),
            sent);
}

// The schema once (issue 12): every topic has a view, and every top-level field of its IDL
// struct (idl/grapple.idl read as text) is a column of it but the header, whose parts are the
// samples table's columns; a scalar column holds the payload's value.
TEST(LogStore, ViewsHaveEveryIdlFieldOfTheirTopic) {
  const std::string path = tempPath(".sqlite");
  {
    ln::LogStore store(path, info(), {});
    appendRobot(store, 3, 0.0);
    store.close({.end_wall_time = 2.0, .stop_reason = "signal", .topics = {}});
  }
  const auto idl = grapple::test_support::readIdl(std::string(GRAPPLE_SOURCE_DIR) + "/idl/grapple.idl");
  Db db(path);
  for (const grapple::monitor::TopicEntry& t : grapple::monitor::topicTable()) {
    SCOPED_TRACE(std::string(t.name));
    const std::string type(t.message_type);
    const auto& s = idl.at(type.substr(type.rfind(':') + 1));
    const std::string columns = db.all("SELECT name FROM pragma_table_info('" + std::string(t.short_name) + "')");
    for (const char* base : {"id", "writer_id", "step", "sim_time_s", "seq", "receive_wall_time", "payload"})
      EXPECT_NE(columns.find(base), std::string::npos) << base << " in " << columns;
    for (const std::string& f : s.fields) {
      if (f == "header") continue;
      EXPECT_EQ(db.count("SELECT count(*) FROM pragma_table_info('" + std::string(t.short_name) + "') WHERE name = '" +
                         f + "'"),
                1)
          << f << " not a column of view " << t.short_name << " (" << columns << ")";
    }
  }
  const auto sent = lt::makeSample<grapple::msg::RobotState>(3, 3, "w");
  EXPECT_EQ(db.real("SELECT json_extract(system_com_I_m, '$[2]') FROM robot_state"), sent.system_com_I_m[2]);
  EXPECT_EQ(db.count("SELECT json_array_length(q_rad) FROM robot_state"), static_cast<long>(sent.q_rad.size()));
}

TEST(LogStore, CommitsEveryBatchRowsAndOnAge) {
  const std::string path = tempPath(".sqlite");
  ln::LogStore store(path, info(), {.batch_rows = 10, .batch_s = 0.5, .overwrite = false});
  for (std::uint64_t k = 0; k < 25; ++k) appendRobot(store, k, 0.0);
  EXPECT_EQ(store.rowsCommitted(), 20u);
  EXPECT_EQ(store.rowsPending(), 5u);
  EXPECT_FALSE(store.flushIfDue(0.4));  // batch opened at t = 0.0 (the 21st row)
  EXPECT_TRUE(store.flushIfDue(0.5));
  EXPECT_EQ(store.rowsCommitted(), 25u);
  EXPECT_EQ(store.commits(), 3u);
  Db db(path);  // a second connection sees exactly the committed rows
  EXPECT_EQ(db.count("SELECT count(*) FROM samples"), 25);
}

// A crash (no close, no destructor) loses at most the open batch: the child appends 2,500 rows
// with 1,000-row batches and _exits; the file has the 2,000 committed ones and opens cleanly.
TEST(LogStore, CrashLosesAtMostTheOpenBatch) {
  const std::string path = tempPath(".sqlite");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    auto* store = new ln::LogStore(path, info(), {.batch_rows = 1000, .batch_s = 1e9, .overwrite = false});
    for (std::uint64_t k = 0; k < 2500; ++k) appendRobot(*store, k, 0.0);
    _exit(store->rowsCommitted() == 2000 ? 0 : 3);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(fs::exists(path + "-wal"));  // not checkpointed: the reader recovers from it
  Db db(path);
  EXPECT_EQ(db.scalar("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(db.count("SELECT count(*) FROM samples"), 2000);
  EXPECT_EQ(db.count("SELECT max(step) FROM samples"), 1999);
  EXPECT_EQ(db.scalar("SELECT clean_shutdown FROM run"), "0");
}

TEST(LogStore, BadPathsAreOneClearErrorNamingThePath) {
  const std::string dir = fs::path(tempPath("")).parent_path().string();
  const auto message = [](const std::string& path, bool overwrite = false) -> std::string {
    try {
      ln::LogStore store(path, info(), {.batch_rows = 1000, .batch_s = 0.1, .overwrite = overwrite});
    } catch (const ln::LogError& e) {
      return e.what();
    }
    return "";
  };
  const std::string missing = dir + "/no/such/dir/x.sqlite";
  EXPECT_EQ(message(missing), "cannot create log file '" + missing + "': directory '" + dir +
                                  "/no/such/dir' does not exist");
  EXPECT_EQ(message(dir), "cannot create log file '" + dir + "': it is a directory");
  const std::string ro = dir + "/readonly";
  fs::create_directories(ro);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  if (::access(ro.c_str(), W_OK) != 0) {  // root can write anyway: nothing to check then
    EXPECT_EQ(message(ro + "/x.sqlite").rfind("cannot create log file '" + ro + "/x.sqlite': directory '" + ro +
                                              "' is not writable",
                                              0),
              0u)
        << message(ro + "/x.sqlite");
  }
  fs::permissions(ro, fs::perms::owner_all);
  const std::string existing = tempPath(".sqlite");
  { ln::LogStore first(existing, info(), {}); }
  EXPECT_EQ(message(existing), "log file '" + existing + "' already exists (pass --overwrite to replace it)");
  EXPECT_EQ(message(existing, true), "");
  const std::string file_as_dir = existing + "/x.sqlite";
  EXPECT_NE(message(file_as_dir).find("is not a directory"), std::string::npos) << message(file_as_dir);
}

// A writer id is one participant's: another DDS writer under it is that participant restarted,
// whose seq starts again (its seq-0 sample is not a re-send of the old one's seq 0); a writer
// resumed from a log adopts the first instance seen.
TEST(SeqTracker, ANewWriterInstanceUnderAnIdIsARestart) {
  ln::SeqTracker t;
  EXPECT_EQ(t.observe("detumbler", 0, 11).verdict, ln::SeqVerdict::kFirst);
  EXPECT_EQ(t.observe("detumbler", 0, 11).verdict, ln::SeqVerdict::kDuplicate);
  EXPECT_EQ(t.observe("detumbler", 0, 12).verdict, ln::SeqVerdict::kRestart);
  EXPECT_EQ(t.observe("detumbler", 1, 12).verdict, ln::SeqVerdict::kNext);
  EXPECT_EQ(t.observe("detumbler", 5, 13).verdict, ln::SeqVerdict::kRestart);  // joined 5 samples late
  EXPECT_EQ(t.restarts(), 2u);
  EXPECT_EQ(t.missedAtStart(), 5u);
  t.resume("plant", 0, 99);
  const ln::SeqResult gap = t.observe("plant", 120, 21);
  EXPECT_EQ(gap.verdict, ln::SeqVerdict::kGap);
  EXPECT_EQ(gap.lost, 20u);
  EXPECT_EQ(t.observe("plant", 121, 21).verdict, ln::SeqVerdict::kNext);
}

TEST(SeqTracker, VerdictsAndCounts) {
  ln::SeqTracker t;
  EXPECT_EQ(t.observe("a", 3).verdict, ln::SeqVerdict::kFirst);  // joined late: 0..2 missed
  EXPECT_EQ(t.observe("a", 4).verdict, ln::SeqVerdict::kNext);
  const ln::SeqResult gap = t.observe("a", 8);
  EXPECT_EQ(gap.verdict, ln::SeqVerdict::kGap);
  EXPECT_EQ(gap.previous, 4u);
  EXPECT_EQ(gap.lost, 3u);
  EXPECT_EQ(t.observe("a", 8).verdict, ln::SeqVerdict::kDuplicate);
  EXPECT_EQ(t.observe("a", 5).verdict, ln::SeqVerdict::kDuplicate);
  EXPECT_EQ(t.observe("a", 9).verdict, ln::SeqVerdict::kNext);  // duplicates keep the last seq
  EXPECT_EQ(t.observe("b", 0).verdict, ln::SeqVerdict::kFirst);   // writers are independent
  EXPECT_EQ(t.observe("b", 0).verdict, ln::SeqVerdict::kDuplicate);  // the plant's step-0 re-send
  EXPECT_EQ(t.observe("b", 2).lost, 1u);
  EXPECT_EQ(t.observe("a", 0).verdict, ln::SeqVerdict::kRestart);
  EXPECT_EQ(t.observe("a", 1).verdict, ln::SeqVerdict::kNext);
  EXPECT_EQ(t.lost(), 4u);
  EXPECT_EQ(t.missedAtStart(), 3u);
  EXPECT_EQ(t.duplicates(), 3u);
  EXPECT_EQ(t.restarts(), 1u);
  EXPECT_EQ(t.writers(), 2u);
}

}  // namespace

namespace {

// A killed logger's log (its open batch lost), continued by a restarted one (--append): the
// rows before are kept and reported per writer, the restart is recorded, new rows follow.
TEST(LogStore, AppendContinuesAKilledLoggersLog) {
  const std::string path = tempPath(".sqlite");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    auto* store = new ln::LogStore(path, info(), {.batch_rows = 100, .batch_s = 1e9, .overwrite = false});
    for (std::uint64_t k = 0; k < 250; ++k) appendRobot(*store, k, 0.0);
    _exit(store->rowsCommitted() == 200 ? 0 : 3);  // killed: 50 rows of the open batch lost
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  {
    ln::LogStore store(path, info(), {.batch_rows = 100, .batch_s = 1e9, .overwrite = false, .append = true});
    const std::vector<ln::LoggedWriter> w = store.logged();
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0].topic, "grapple/robot_state");
    EXPECT_EQ(w[0].writer_id, "w");
    EXPECT_EQ(w[0].first_seq, 0u);
    EXPECT_EQ(w[0].last_seq, 199u);
    EXPECT_EQ(w[0].rows, 200u);
    ln::SeqTracker seq;
    seq.resume(w[0].writer_id, w[0].first_seq, w[0].last_seq);
    const ln::SeqResult r = seq.observe("w", 300);
    EXPECT_EQ(r.verdict, ln::SeqVerdict::kGap);
    EXPECT_EQ(r.lost, 100u);  // 200..299: the lost batch and the time it was down
    store.recordGap("grapple/robot_state", "w", r.previous, 300, 0.0, 0.0);
    for (std::uint64_t k = 300; k < 310; ++k) appendRobot(store, k, 0.0);
    store.close({.end_wall_time = 2.0, .stop_reason = "signal", .topics = {}});
  }
  Db db(path);
  EXPECT_EQ(db.count("SELECT count(*) FROM samples"), 210);
  EXPECT_EQ(db.count("SELECT count(*) FROM logger_restarts WHERE rows_before = 200"), 1);
  EXPECT_EQ(db.count("SELECT lost FROM seq_gaps"), 100);
  EXPECT_EQ(db.scalar("SELECT clean_shutdown FROM run"), "1");
}

TEST(LogStore, AppendRefusesWhatIsNotThisRunsLog) {
  const auto message = [](const std::string& path, const ln::RunInfo& run) -> std::string {
    try {
      ln::LogStore store(path, run, {.batch_rows = 1000, .batch_s = 0.1, .overwrite = false, .append = true});
    } catch (const ln::LogError& e) {
      return e.what();
    }
    return "";
  };
  const std::string missing = tempPath(".sqlite");
  EXPECT_EQ(message(missing, info()), "--append: log file '" + missing + "' does not exist (or is not a file)");
  const std::string other = tempPath("-other.sqlite");
  { ln::LogStore first(other, info(), {}); }
  ln::RunInfo mine = info();
  mine.run_id = "mine";
  EXPECT_EQ(message(other, mine), "--append: log file '" + other + "' is the log of run 'unit', not of run 'mine'");
  const std::string text = tempPath(".txt");
  std::FILE* f = std::fopen(text.c_str(), "w");
  std::fputs("not a database, just some text that is long enough to be read as a header by SQLite\n", f);
  std::fclose(f);
  EXPECT_NE(message(text, info()).find("log file '" + text + "'"), std::string::npos) << message(text, info());
  try {
    ln::LogStore both(other, info(), {.batch_rows = 1000, .batch_s = 0.1, .overwrite = true, .append = true});
    ADD_FAILURE() << "--append with --overwrite accepted";
  } catch (const ln::LogError& e) {
    EXPECT_NE(std::string(e.what()).find("--append and --overwrite exclude each other"), std::string::npos) << e.what();
  }
}

}  // namespace

// The logger tests' read side of a log file: a plain SQLite connection, as a user would open it.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace grapple::logger_test {

struct Row {
  std::int64_t id, step, seq;
  std::string writer_id, payload;
  double sim_time_s;
};

// Read side: a plain connection, as a user would open the file.
class Db {
 public:
  explicit Db(const std::string& path) {
    EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK) << path;
  }
  ~Db() { sqlite3_close(db_); }
  // First column of the first row, as text ("" if no row).
  std::string scalar(const std::string& sql) {
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sql << ": " << sqlite3_errmsg(db_);
    std::string out;
    if (st && sqlite3_step(st) == SQLITE_ROW && sqlite3_column_text(st, 0)) {
      out = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    }
    sqlite3_finalize(st);
    return out;
  }
  long count(const std::string& sql) { return std::stol(scalar(sql)); }
  // First column of the first row as a double (the stored 8 bytes, not a printed form).
  double real(const std::string& sql) {
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sql;
    double out = std::nan("");
    if (st && sqlite3_step(st) == SQLITE_ROW) out = sqlite3_column_double(st, 0);
    sqlite3_finalize(st);
    return out;
  }
  // Every column of every row, joined by '|' (EXPLAIN QUERY PLAN has its text in column 3).
  std::string all(const std::string& sql) {
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sql;
    std::string out;
    while (st && sqlite3_step(st) == SQLITE_ROW) {
      for (int c = 0; c < sqlite3_column_count(st); ++c) {
        const unsigned char* t = sqlite3_column_text(st, c);
        out += std::string(t ? reinterpret_cast<const char*>(t) : "") + "|";
      }
    }
    sqlite3_finalize(st);
    return out;
  }

  // Every sample of a topic in insertion order.
  std::vector<Row> rows(const std::string& topic) {
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_,
                                 "SELECT id, step, seq, writer_id, payload, sim_time_s FROM samples WHERE topic = ? "
                                 "ORDER BY id",
                                 -1, &st, nullptr),
              SQLITE_OK);
    sqlite3_bind_text(st, 1, topic.c_str(), -1, SQLITE_TRANSIENT);
    std::vector<Row> out;
    while (sqlite3_step(st) == SQLITE_ROW) {
      out.push_back({sqlite3_column_int64(st, 0), sqlite3_column_int64(st, 1), sqlite3_column_int64(st, 2),
                     reinterpret_cast<const char*>(sqlite3_column_text(st, 3)),
                     reinterpret_cast<const char*>(sqlite3_column_text(st, 4)), sqlite3_column_double(st, 5)});
    }
    sqlite3_finalize(st);
    return out;
  }

 private:
  sqlite3* db_ = nullptr;
};

}  // namespace grapple::logger_test

// grapple-logger-bench [N] [dir]: samples/s of the logger's per-sample path on one core, each
// against a baseline measured in the same run (no absolute number is asserted anywhere).
//   json      toJson + dump of a 7-joint robot_state (the baseline: work any JSON log must do)
//   store     json + LogStore::append, default batching (1000 rows / 100 ms), WAL, incl. close
//   insert    LogStore::append alone, payloads serialized beforehand (the SQLite share)
//   per-row   json + append with one transaction per sample (what batching saves)
// A mission's state stream at 1 kHz is 4,000 samples/s (clock, robot, target state, command).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "grapple/monitor/json.hpp"
#include "log_store.hpp"
#include "samples.hpp"

namespace {

namespace ln = grapple::logger_node;
using grapple::msg::RobotState;

double nowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

ln::RunInfo info() {
  ln::RunInfo r;
  r.run_id = "bench";
  r.vendor = "none";
  r.topics = "grapple/robot_state";
  r.grapple_version = "bench";
  r.host = "bench";
  return r;
}

std::string freshPath(const std::string& dir, const std::string& name) {
  const std::string p = dir + "/grapple-logger-bench-" + std::to_string(getpid()) + "-" + name + ".sqlite";
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(p + s);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::stoul(argv[1]) : 20000;
  const std::string dir = argc > 2 ? argv[2] : std::filesystem::temp_directory_path().string();
  std::vector<RobotState> samples;
  samples.reserve(n);
  for (std::size_t k = 0; k < n; ++k) samples.push_back(grapple::logger_test::makeSample<RobotState>(k, k, "plant"));

  // json (baseline)
  std::string payload;
  std::size_t bytes = 0;
  double t0 = nowS();
  for (const RobotState& s : samples) {
    payload = grapple::monitor::toJson(s).dump();
    bytes += payload.size();
  }
  const double json_s = nowS() - t0;

  // store: the logger's path
  const std::string store_path = freshPath(dir, "store");
  t0 = nowS();
  {
    ln::LogStore store(store_path, info(), {});
    for (const RobotState& s : samples) {
      payload = grapple::monitor::toJson(s).dump();
      const double now = nowS();
      store.append("grapple/robot_state", s.header, now, payload, now);
      store.flushIfDue(now);
    }
    store.close({.end_wall_time = 0, .stop_reason = "bench", .topics = {}});
  }
  const double store_s = nowS() - t0;
  const auto file_bytes = std::filesystem::file_size(store_path);

  // insert only
  std::vector<std::string> payloads;
  payloads.reserve(n);
  for (const RobotState& s : samples) payloads.push_back(grapple::monitor::toJson(s).dump());
  const std::string insert_path = freshPath(dir, "insert");
  t0 = nowS();
  {
    ln::LogStore store(insert_path, info(), {});
    for (std::size_t k = 0; k < n; ++k) {
      const double now = nowS();
      store.append("grapple/robot_state", samples[k].header, now, payloads[k], now);
      store.flushIfDue(now);
    }
    store.close({.end_wall_time = 0, .stop_reason = "bench", .topics = {}});
  }
  const double insert_s = nowS() - t0;

  // per-row transactions (fewer samples: it is slow)
  const std::size_t n_row = std::min<std::size_t>(n, 2000);
  const std::string row_path = freshPath(dir, "perrow");
  t0 = nowS();
  {
    ln::LogStore store(row_path, info(), {.batch_rows = 1, .batch_s = 0.1, .overwrite = false});
    for (std::size_t k = 0; k < n_row; ++k) {
      payload = grapple::monitor::toJson(samples[k]).dump();
      const double now = nowS();
      store.append("grapple/robot_state", samples[k].header, now, payload, now);
    }
    store.close({.end_wall_time = 0, .stop_reason = "bench", .topics = {}});
  }
  const double row_s = nowS() - t0;

  const double json_rate = n / json_s, store_rate = n / store_s, insert_rate = n / insert_s,
               row_rate = n_row / row_s;
  std::printf("grapple-logger-bench: %zu robot_state samples, %.0f B JSON each, file %.1f MB (%.0f B/row)\n", n,
              static_cast<double>(bytes) / n, file_bytes / 1e6, static_cast<double>(file_bytes) / n);
  std::printf("  %-8s %10.0f samples/s  (baseline)\n", "json", json_rate);
  std::printf("  %-8s %10.0f samples/s  %.2f x json, %.1f x a 1 kHz mission's 4,000/s\n", "store", store_rate,
              store_rate / json_rate, store_rate / 4000.0);
  std::printf("  %-8s %10.0f samples/s  %.2f x json\n", "insert", insert_rate, insert_rate / json_rate);
  std::printf("  %-8s %10.0f samples/s  %.3f x json (%zu samples, one transaction each)\n", "per-row", row_rate,
              row_rate / json_rate, n_row);
  std::printf("{\"samples\":%zu,\"json_per_s\":%.0f,\"store_per_s\":%.0f,\"insert_per_s\":%.0f,\"per_row_per_s\":%.0f,"
              "\"store_vs_json\":%.3f,\"store_vs_4khz\":%.2f}\n",
              n, json_rate, store_rate, insert_rate, row_rate, store_rate / json_rate, store_rate / 4000.0);
  for (const std::string& p : {store_path, insert_path, row_path}) std::filesystem::remove(p);
  return 0;
}

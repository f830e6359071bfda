// grapple-logger: every topic of a run into one SQLite file (mission.md "Participants",
// docs/logger.md). Flags, then logger_node::run, then one JSON line on stdout (the launcher
// reads it). Bad flags -> one line on stderr, exit 2; a bad --log path or a bus error -> one
// line on stderr, exit 1. SIGINT/SIGTERM flush and close the file and still print the line.
#include <cstdio>

#include "grapple/monitor/topic_table.hpp"
#include "grapple/participant/cli.hpp"
#include "logger_node.hpp"

int main(int argc, char** argv) {
  namespace ln = grapple::logger_node;
  namespace gp = grapple::participant;
  CLI::App app{"grapple-logger: log every topic of a run (partition = run id) to SQLite"};
  ln::NodeOptions o;
  std::string dds;
  bool print_dds_config = false;
  gp::addCommonFlags(app, o, dds, print_dds_config, "accepted for a uniform command line; the logger does not pace",
                     "with --wait-writers: how long to wait for those writers [s] (default 30)");
  app.get_option("--scenario")->required(false)->description("Scenario YAML file (optional; recorded in the run table)");
  app.add_option("--log", o.log, "SQLite file to create (default: grapple-<run-id>.sqlite here)");
  app.add_flag("--overwrite", o.store.overwrite, "replace an existing --log file");
  app.add_flag("--append", o.store.append,
               "continue the existing --log file of this run (a restarted logger): what it missed meanwhile is "
               "counted lost (table seq_gaps), table logger_restarts records the restart")
      ->excludes("--overwrite");
  app.add_option("--topics", o.topics, "comma-separated subset (robot_state,clock,...; default: all)")
      ->delimiter(',');
  app.add_flag("--until-terminal", o.until_terminal,
               "stop after a terminal mission_status (STABILIZED/ABORTED/SAFE/TIMEOUT) + --drain");
  app.add_option("--drain", o.drain_s, "with --until-terminal: keep logging this long after it [s]")
      ->check(grapple::participant::kNonNegativeNumber);
  app.add_option("--timeout", o.timeout_s, "stop after this long without any sample [s] (0: never)")
      ->check(grapple::participant::kNonNegativeNumber);
  app.add_option("--batch-rows", o.store.batch_rows, "commit every N rows (crash loses at most one batch)")
      ->check(grapple::participant::kPositiveNumber);
  double batch_ms = o.store.batch_s * 1e3;
  app.add_option("--batch-ms", batch_ms, "... or every T ms, whichever first")->check(grapple::participant::kPositiveNumber);
  std::vector<std::string> wait_writers;
  app.add_option("--wait-writers", wait_writers,
                 "TOPIC=N,...: before reading step_state (the plant waits for that reader), wait until N writers "
                 "of each TOPIC match as the logger sees them (e.g. actuator_command=1)")
      ->delimiter(',')
      ->check([](const std::string& v) -> std::string {
        const std::size_t eq = v.find('=');
        if (eq == std::string::npos || eq == 0) return "'" + v + "' is not TOPIC=N";
        try {
          grapple::monitor::resolveTopic(v.substr(0, eq));
          std::size_t used = 0;
          const int n = std::stoi(v.substr(eq + 1), &used);
          if (used != v.size() - eq - 1 || n < 1) return "'" + v + "': N must be a positive integer";
        } catch (const std::exception& e) {
          return "'" + v + "': " + e.what();
        }
        return "";
      });
  if (const auto code = gp::parse(app, argc, argv, "grapple-logger", dds, o.vendor)) return *code;
  for (const std::string& w : wait_writers) o.wait_writers[w.substr(0, w.find('='))] = std::stoi(w.substr(w.find('=') + 1));
  if (const auto code = gp::printDdsConfigIf(print_dds_config, "grapple-logger", o, "logger")) return *code;
  o.store.batch_s = batch_ms / 1e3;
  const std::atomic<bool>& stop = gp::installStopHandlers();
  return gp::run("grapple-logger", [&] {
    const ln::RunSummary s = ln::run(o, stop);
    std::printf("%s\n", ln::summaryJson(s).dump().c_str());
    std::fflush(stdout);
    return 0;
  });
}

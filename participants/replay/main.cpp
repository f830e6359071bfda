// grapple-replay LOG [--rate X] [--dds V] [--domain N] [--run-id ID] [--topics a,b,...]
//   [--wait-readers N] [--wait-s S] [--secure DIR [--identity NAME]]
// Publishes a logged run back onto the bus (docs/replay.md), so grapple-monitor, a second logger
// or any DDS tool sees it as live. One JSON line on stdout at the end. Bad flags -> exit 2; a bad
// log or a bus error -> one line on stderr, exit 1. SIGINT/SIGTERM stop it.
#include <cstdio>

#include "grapple/participant/cli.hpp"
#include "replay_node.hpp"

int main(int argc, char** argv) {
  namespace rn = grapple::replay_node;
  namespace gp = grapple::participant;
  CLI::App app{"grapple-replay: publish a logged run onto the bus with its original timing"};
  rn::NodeOptions o;
  std::string dds;
  app.add_option("log", o.log, "SQLite log of a run (grapple-logger)")->required();
  app.add_option("--dds", dds, "cyclonedds | fastdds (default: $GRAPPLE_DDS, else cyclonedds)");
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--run-id", o.run_id, "run id (DDS partition) to publish in (default: the log's own)")
      ->check([](const std::string& v) { return grapple::bus::runIdProblem(v); });
  app.add_option("--rate", o.rate, "x the logged timing (2: twice as fast); 0: as fast as the readers take it")
      ->check(grapple::participant::kNonNegativeNumber);
  app.add_option("--topics", o.topics, "comma-separated subset (robot_state,clock,...; default: all)")->delimiter(',');
  app.add_option("--wait-readers", o.wait_readers, "wait for this many readers on every topic before the first sample")
      ->check(grapple::participant::kNonNegativeNumber);
  app.add_option("--wait-s", o.wait_s, "... within this long [s]")->check(grapple::participant::kNonNegativeNumber);
  bool print_dds_config = false;
  gp::addNetworkFlags(app, o.net, print_dds_config);
  gp::addSecurityFlags(app, o.security, true);
  if (const auto code = gp::parse(app, argc, argv, "grapple-replay", dds, o.vendor)) return *code;
  if (const auto code = gp::printDdsConfigIf(print_dds_config, "grapple-replay", o, "replay")) return *code;
  const std::atomic<bool>& stop = gp::installStopHandlers();
  return gp::run("grapple-replay", [&] {
    const rn::RunSummary s = rn::run(o, stop);
    std::printf("%s\n", rn::summaryJson(s).dump().c_str());
    std::fflush(stdout);
    return s.stopped ? 130 : (s.acknowledged ? 0 : 1);
  });
}

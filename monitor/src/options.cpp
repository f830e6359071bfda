// Flag parsing for grapple-monitor. No DDS here: bad input is rejected before a participant
// exists, so errors are immediate and testable without a bus.
#include <cstdlib>
#include <ostream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "grapple/monitor/cli.hpp"
#include "grapple/participant/number_flags.hpp"

namespace grapple::monitor {
namespace {

// CLI11 messages are one line already; keep it so if one ever is not.
std::string oneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}


}  // namespace

std::variant<Options, int> parseCommandLine(int argc, const char* const* argv, std::ostream& out,
                                            std::ostream& err) {
  Options o;
  CLI::App app{"grapple-monitor: inspect grapple's DDS topics (like `ros2 topic`)",
               "grapple-monitor"};
  app.fallthrough();  // global flags are accepted after the subcommand too (inherited)
  // At most one; "none" is reported by us below, so an unknown word is called an unknown word
  // (CLI11 would say "A subcommand is required" before looking at it).
  app.require_subcommand(0, 1);
  app.set_help_all_flag("--help-all", "Help for every subcommand");

  if (const char* env = std::getenv("GRAPPLE_DDS"); env != nullptr && *env != '\0') {
    o.vendor = env;  // validated below like the flag, so a bad GRAPPLE_DDS is a clear error
  }
  const std::vector<std::string> vendors{"cyclonedds", "fastdds"};
  app.add_option("--dds", o.vendor, "DDS vendor: cyclonedds | fastdds (default $GRAPPLE_DDS, else cyclonedds)");
  app.add_option("--domain", o.domain, "DDS domain id (0..232)")->check(CLI::Range(0, 232));
  app.add_option("--run-id", o.run_id, "run id (DDS partition); list/info: show only this run")
      ->check([](const std::string& v) { return grapple::bus::runIdProblem(v); });
  double timeout = 0.0;
  auto* timeoutOpt =
      app.add_option("--timeout", timeout,
                     "seconds: echo/hz exit 2 after this long without a sample; list/info "
                     "discover this long (default 2) and exit 2 if nothing was seen")
          ->check(grapple::participant::kPositiveNumber);
  app.add_flag("--json", o.json, "one JSON object per line");
  app.add_option("--iface", o.net.iface,
                 "network interface (name or this host's IPv4 address) for DDS (default: $GRAPPLE_DDS_IFACE, else "
                 "loopback)");
  app.add_option("--peers", o.net.peers,
                 "hosts whose participants to discover by unicast, comma-separated (default: $GRAPPLE_DDS_PEERS, "
                 "else multicast on --iface)")
      ->delimiter(',');
  app.add_flag("--print-dds-config", o.print_dds_config,
               "print the DDS vendor configuration generated for these flags and exit");
  app.add_option("--secure", o.security.dir,
                 "DDS Security: the files of scripts/make-security.sh DIR (docs/security.md); identity: monitor")
      ->check([](const std::string& dir) { return grapple::bus::securityDirProblem(dir); });
  app.add_option("--identity", o.security.identity, "with --secure: the identity (a folder of DIR; default monitor)")
      ->needs("--secure");

  std::string topicName;
  auto* list = app.add_subcommand("list", "topics seen on the domain: type, writers (vendor), readers");
  auto* info = app.add_subcommand("info", "a topic's type, QoS, endpoints with vendor, partitions");
  info->add_option("topic", topicName, "topic, e.g. grapple/robot_state or robot_state")->required();

  auto* echo = app.add_subcommand("echo", "print samples: YAML documents separated by ---, or JSON lines");
  echo->add_option("topic", topicName, "topic, e.g. grapple/robot_state or robot_state")->required();
  bool once = false;
  std::size_t echoCount = 0;
  std::string field;
  echo->add_flag("--once", once, "print one sample and exit");
  auto* echoCountOpt =
      echo->add_option("--count", echoCount, "print N samples and exit")->check(grapple::participant::kPositiveNumber);
  auto* fieldOpt = echo->add_option("--field", field, "print only this field: a.b.c, array index as q_rad.2");
  echo->add_option("--max-array", o.max_array,
                   "YAML: print arrays longer than N as <array of N> (0 = all)");

  auto* hz = app.add_subcommand("hz", "arrival rate, min/max/std of the period, once per second");
  hz->add_option("topic", topicName, "topic, e.g. grapple/robot_state or robot_state")->required();
  std::size_t hzCount = 0;
  auto* hzCountOpt =
      hz->add_option("--count", hzCount, "stop after N reports")->check(grapple::participant::kPositiveNumber);
  hz->add_option("--window", o.window, "periods in the sliding window (default 1000)")
      ->check(grapple::participant::kPositiveNumber);

  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty() && !o.print_dds_config) {
      err << "grapple-monitor: error: a subcommand is required: list, echo TOPIC, hz TOPIC or "
             "info TOPIC (see --help)\n";
      return kExitUsage;
    }
    if (o.vendor != vendors[0] && o.vendor != vendors[1]) {
      throw CLI::ValidationError("--dds", "'" + o.vendor + "' is not a DDS vendor (valid: cyclonedds, fastdds)" +
                                              (app.get_option("--dds")->count() == 0 ? " [from GRAPPLE_DDS]" : ""));
    }
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {  // --help / --help-all
      app.exit(e, out, err);
      return kExitOk;
    }
    err << "grapple-monitor: error: " << oneLine(e.what()) << " (see --help)\n";
    return kExitUsage;
  }

  if (timeoutOpt->count() > 0) o.timeout_s = timeout;
  if (o.print_dds_config && app.get_subcommands().empty()) return o;
  try {
    if (*list) {
      o.command = Command::kList;
    } else {
      o.command = *echo ? Command::kEcho : *hz ? Command::kHz : Command::kInfo;
      o.topic = &resolveTopic(topicName);
    }
    if (*echo) {
      if (once && echoCountOpt->count() > 0 && echoCount != 1) {
        throw std::invalid_argument("--once and --count " + std::to_string(echoCount) + " disagree");
      }
      if (once) o.count = 1;
      if (echoCountOpt->count() > 0) o.count = echoCount;
      if (fieldOpt->count() > 0) {
        o.field = FieldPath::parse(field);
        o.field->validate(defaultSampleJson(*o.topic));
      }
    }
    if (*hz && hzCountOpt->count() > 0) o.count = hzCount;
  } catch (const std::exception& e) {  // TopicError, FieldError, invalid_argument
    err << "grapple-monitor: error: " << oneLine(e.what()) << "\n";
    return kExitUsage;
  }
  return o;
}

}  // namespace grapple::monitor

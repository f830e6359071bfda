// The flags every participant shares (mission.md "Command line") and the one way a participant
// main turns errors into exit codes: bad flags -> "<program>: <message>" on stderr, exit 2;
// a set-up or run failure -> "<program>: error: <message>", exit 1.
#pragma once

#include <CLI/CLI.hpp>

#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "grapple/bus/bus.hpp"
#include "grapple/participant/number_flags.hpp"

namespace grapple::participant {

// --iface NAME|ADDRESS and --peers HOST,... into `net` (docs/distributed.md), and
// --print-dds-config into `print`: every participant, the launcher and the monitor take them.
void addNetworkFlags(CLI::App& app, bus::NetworkOptions& net, bool& print);

// --secure DIR into security.dir (docs/security.md: the files of scripts/make-security.sh; a DIR
// without ca.pem or governance.p7s is refused naming the file), and with `identity` also
// --identity NAME (default: the participant's name). Every participant, the launcher and the
// monitor take --secure.
void addSecurityFlags(CLI::App& app, bus::SecurityOptions& security, bool identity = false);

// The --print-dds-config action: ddsConfig(options) on stdout. Returns the exit code (0; 1 with
// "<program>: error: ..." for an interface or peer that does not resolve).
int printDdsConfig(const char* program, const bus::ParticipantOptions& options);

// Adds --scenario (required), --dds, --domain, --run-id, --realtime, --wait-s, the network
// flags and --secure to `app`, writing into any options struct with the fields scenario, domain,
// run_id, realtime, wait_s, net (bus::NetworkOptions) and security (bus::SecurityOptions).
// The vendor is resolved by parse() below (flag, else $GRAPPLE_DDS, else cyclonedds).
template <class Options>
void addCommonFlags(CLI::App& app, Options& o, std::string& dds, bool& print_dds_config,
                    const std::string& realtime_help, const std::string& wait_help) {
  app.add_option("--scenario", o.scenario, "Scenario YAML file")->required();
  app.add_option("--dds", dds, "cyclonedds | fastdds (default: $GRAPPLE_DDS, else cyclonedds)");
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--run-id", o.run_id, "run id (DDS partition): keeps concurrent runs apart")
      ->check([](const std::string& v) { return grapple::bus::runIdProblem(v); });
  app.add_option("--realtime", o.realtime, realtime_help)->check(grapple::participant::kPositiveNumber);
  app.add_option("--wait-s", o.wait_s, wait_help)->check(grapple::participant::kNonNegativeNumber);
  addNetworkFlags(app, o.net, print_dds_config);
  addSecurityFlags(app, o.security);
}

// For a participant main after parse(): nullopt to go on, else the exit code of
// --print-dds-config (printed for a participant of `name` with o's vendor, domain, run id,
// network and security).
template <class Options>
std::optional<int> printDdsConfigIf(bool print, const char* program, const Options& o, const char* name) {
  if (!print) return std::nullopt;
  return printDdsConfig(program, {.vendor = o.vendor, .domain = o.domain, .run_id = o.run_id, .name = name,
                                  .net = o.net, .starts = {}, .security = o.security});
}

// Parses argv and resolves `dds` into `vendor`. Returns std::nullopt on success, else the exit
// code to return from main (0 for --help, 2 for a bad flag or vendor, message already printed).
std::optional<int> parse(CLI::App& app, int argc, char** argv, const char* program,
                         const std::string& dds, bus::Vendor& vendor);

// Runs `body` (returns the exit code); an exception becomes "<program>: error: ..." and exit 1.
int run(const char* program, const std::function<int()>& body);

// SIGINT/SIGTERM/SIGHUP set the returned flag (a participant loop polls it).
std::atomic<bool>& installStopHandlers();


}  // namespace grapple::participant

// grapple-replay's loop: every sample of a log, in logged order, written back onto the bus on
// its own topic with its header as logged (writer id, step, seq), at the logged arrival times
// scaled by the rate, or as fast as the readers take them (rate 0). docs/replay.md.
#pragma once

#include <atomic>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "grapple/bus/bus.hpp"

namespace grapple::replay_node {

struct NodeOptions {
  std::string log;
  bus::Vendor vendor = bus::Vendor::kCycloneDds;
  int domain = 0;
  std::string run_id;              // "": the log's own run id
  bus::NetworkOptions net;         // --iface / --peers
  bus::SecurityOptions security;   // --secure DIR [--identity NAME] (default identity: replay)
  double rate = 1.0;               // x the logged timing; 0: as fast as possible
  std::vector<std::string> topics; // subset (names as grapple-monitor takes them); empty: all
  int wait_readers = 0;            // before the first sample: this many readers on every topic
  double wait_s = 10.0;            // ... within this long [s]
};

struct RunSummary {
  std::map<std::string, long long> written;  // per topic
  long long total = 0;
  double wall_time_s = 0.0;
  double logged_span_s = 0.0;  // first to last logged arrival
  bool acknowledged = true;    // every reader acknowledged every sample at the end
  bool stopped = false;        // by a signal
};

RunSummary run(const NodeOptions& o, const std::atomic<bool>& stop);
nlohmann::ordered_json summaryJson(const RunSummary& s);

}  // namespace grapple::replay_node

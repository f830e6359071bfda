#pragma once
// A campaign's results in one SQLite file (docs/campaigns.md): the campaign (its file's text),
// one row per finished run (outcome, pass, the bounds it broke, wall time, its summary JSON, the
// command that reruns it), its dispersed values and every numeric summary key (vectors by
// component: key[i]). A run is written in one transaction when it ends, so a campaign killed
// midway keeps every finished run and --resume does only the others.
#include <sqlite3.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign.hpp"

namespace grapple::campaign {

struct RunRecord {
  std::uint64_t run = 0;
  std::string outcome;          // the summary's; "ERROR" when the run gave none
  bool passed = false;
  std::vector<std::string> broken;  // bounds broken, or the error
  double wall_time_s = 0.0;
  int exit_code = 0;
  std::string scenario;         // the dispersed scenario file
  std::string command;          // reruns it alone
  nlohmann::json summary;       // null when the run gave none
  std::vector<Value> values;
};

class Store {
 public:
  // Opens (creating) `path`. A new file records the campaign; an existing one must be this
  // campaign's (same file text), else StoreError naming both. Throws CampaignError.
  Store(const std::string& path, const Campaign& c, const std::string& mode);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  // The campaign a store was made for (as recorded: name, file, text, scenario, runs, seed;
  // no dispersions or bounds parsed). Throws CampaignError.
  static Campaign recorded(const std::string& path);
  // Merges the runs of `parts` (stores of the same campaign file text, e.g. the folders of a
  // Slurm array's tasks) into the store at `into` (created from the first part when absent).
  // Returns the number of runs taken. Throws CampaignError naming a part of another campaign.
  static std::size_t merge(const std::string& into, const std::vector<std::string>& parts);

  std::set<std::uint64_t> finishedRuns() const;
  void record(const RunRecord& r);  // replaces an earlier record of the run
  std::vector<RunRecord> all() const;
  const std::string& path() const { return path_; }

 private:
  void exec(const std::string& sql) const;
  std::string path_;
  sqlite3* db_ = nullptr;
};

}  // namespace grapple::campaign

#pragma once
// A campaign's figures (docs/campaigns.md, "The report"): from its store, the success rate with
// its 95 % Wilson interval, the percentiles of the mission's figures and the worst runs with the
// command that reruns each; and the report folder: an HTML page with that table, a histogram of
// each figure and scatter plots of the figures against each dispersed key (gnuplot, data and
// scripts kept beside the figures).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign.hpp"
#include "store.hpp"

namespace grapple::campaign {

// `runs`: the store's records (Store::all), read once for the summary and the report.
nlohmann::ordered_json summarize(const Campaign& c, const std::string& store_path, const std::vector<RunRecord>& runs);
void printSummary(const nlohmann::ordered_json& summary);
// Writes dir/index.html and the figures; returns the figures' names. Throws std::runtime_error
// (gnuplot missing or failing, a file not written).
std::vector<std::string> writeReport(const nlohmann::ordered_json& summary, const std::vector<RunRecord>& runs,
                                     const std::filesystem::path& dir);

}  // namespace grapple::campaign

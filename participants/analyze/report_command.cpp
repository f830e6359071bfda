// grapple-analyze report LOG [--out DIR] [--format html|md] [--json]
// From a mission's SQLite log alone, the review table and figures (report.hpp, docs/report.md).
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "report.hpp"

namespace grapple::analyze {
namespace {

namespace fs = std::filesystem;

struct ReportFlags {
  std::string log;
  std::string out;
  std::string format = "html";
  bool json = false;
};

std::string defaultOut(const std::string& log) {
  fs::path p(log);
  return (p.parent_path() / (p.stem().string() + "-report")).string();
}

void run(const ReportFlags& o) {
  const ReportData data = readReport(o.log);  // every check of the log before anything is written
  const std::string out = o.out.empty() ? defaultOut(o.log) : o.out;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw std::runtime_error(fmt::format("--out {}: cannot create the folder ({})", out, ec.message()));
  const std::vector<std::string> figures = drawFigures(data, out);
  nlohmann::ordered_json table = reportTable(data);
  const std::string page = writePage(data, table, figures, out, o.format);
  {
    std::ofstream(fs::path(out) / "report.json") << table.dump(2) << "\n";
  }
  if (o.json) {
    nlohmann::ordered_json j = table;
    j["page"] = page;
    j["figures"] = figures;
    fmt::print("{}\n", j.dump());
    return;
  }
  fmt::print("{} {}: {}\n", data.scenario ? data.scenario->name : "mission", data.outcome, data.reason);
  for (const std::string& n : data.notes) fmt::print("note: {}\n", n);
  if (table["summary_mismatches"].is_array() && !table["summary_mismatches"].empty())
    fmt::print("note: recomputed from the log, these differ from the launcher's summary: {}\n",
               table["summary_mismatches"].dump());
  fmt::print("{} figures (SVG and PNG) in {}\n", figures.size(), out);
  fmt::print("report: {}\n", page);
}

}  // namespace

void addReportCommand(CLI::App& app) {
  auto o = std::make_shared<ReportFlags>();
  CLI::App* cmd = app.add_subcommand(
      "report", "the review table and figures of a mission, from its SQLite log alone (docs/report.md)");
  cmd->add_option("log", o->log, "SQLite log of a mission (grapple-launch --log)")->required();
  cmd->add_option("--out", o->out, "output folder (default: <log without .sqlite>-report beside the log)");
  cmd->add_option("--format", o->format, "page format")->check(CLI::IsMember({"html", "md"}));
  cmd->add_flag("--json", o->json, "print the table as one JSON object (with the page and figure names)");
  cmd->callback([o] { run(*o); });
}

}  // namespace grapple::analyze

// A campaign's figures and its report folder: report.hpp.
#include "report.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>

#include "gnuplot.hpp"

namespace grapple::campaign {
namespace {

namespace fs = std::filesystem;

// A figure of mission.md in a run's summary (a vector key by its largest |component|).
std::optional<double> figure(const nlohmann::json& s, const std::string& key) {
  if (!s.is_object() || !s.contains(key)) return std::nullopt;
  const nlohmann::json& v = s[key];
  if (v.is_number()) return v.get<double>();
  if (v.is_array() && !v.empty()) {
    double m = -INFINITY;
    for (const auto& x : v)
      if (x.is_number()) m = std::max(m, std::abs(x.get<double>()));
    return std::isfinite(m) ? std::optional<double>(m) : std::nullopt;
  }
  return std::nullopt;
}

const std::vector<std::string>& figureKeys() {
  static const std::vector<std::string> k = {"measured_fmax_n", "detumble_time_s", "max_abs_ee_torque_nm",
                                             "max_base_rate_settled_rad_s", "max_ee_pos_err_m", "max_ee_att_err",
                                             "contact_onset_velocity_m_s"};
  return k;
}

std::string html(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

}  // namespace

// The campaign's figures from its store: success rate, percentiles, worst runs.
nlohmann::ordered_json summarize(const Campaign& c, const std::string& store_path, const std::vector<RunRecord>& runs) {
  std::uint64_t passed = 0;
  std::map<std::string, std::uint64_t> outcomes;
  for (const RunRecord& r : runs) {
    passed += r.passed ? 1 : 0;
    ++outcomes[r.outcome];
  }
  nlohmann::ordered_json j;
  j["campaign"] = c.file;
  j["name"] = c.name;
  j["scenario"] = c.scenario;
  j["store"] = store_path;
  j["runs"] = c.runs;
  j["runs_done"] = runs.size();
  j["passed"] = passed;
  const auto [lo, hi] = wilson95(passed, runs.size());
  j["success_rate"] = runs.empty() ? nlohmann::json(nullptr) : nlohmann::json(static_cast<double>(passed) / runs.size());
  j["success_rate_95"] = {lo, hi};
  j["outcomes"] = outcomes;
  nlohmann::ordered_json pct;
  for (const std::string& key : figureKeys()) {
    std::vector<double> v;
    for (const RunRecord& r : runs)
      if (const auto x = figure(r.summary, key)) v.push_back(*x);
    if (v.empty()) continue;
    pct[key] = {{"n", v.size()}, {"p5", percentile(v, 5)}, {"p50", percentile(v, 50)},
                {"p95", percentile(v, 95)}, {"max", percentile(v, 100)}};
  }
  j["percentiles"] = pct;
  // The worst runs: every failed one first, then the largest peak forces.
  std::vector<const RunRecord*> order;
  for (const RunRecord& r : runs) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [&](const RunRecord* a, const RunRecord* b) {
    if (a->passed != b->passed) return !a->passed;
    return figure(a->summary, "measured_fmax_n").value_or(INFINITY) > figure(b->summary, "measured_fmax_n").value_or(INFINITY);
  });
  nlohmann::ordered_json worst = nlohmann::json::array();
  for (std::size_t i = 0; i < order.size() && i < 5; ++i) {
    const RunRecord& r = *order[i];
    nlohmann::ordered_json w;
    w["run"] = r.run;
    w["outcome"] = r.outcome;
    w["passed"] = r.passed;
    w["broken"] = r.broken;
    w["measured_fmax_n"] = figure(r.summary, "measured_fmax_n") ? nlohmann::json(*figure(r.summary, "measured_fmax_n")) : nullptr;
    nlohmann::ordered_json vals;
    for (const Value& v : r.values) vals[v.key] = v.number ? nlohmann::json(*v.number) : nlohmann::json(v.text);
    w["values"] = vals;
    w["rerun"] = r.command;
    worst.push_back(w);
  }
  j["worst_runs"] = worst;
  return j;
}

void printSummary(const nlohmann::ordered_json& j) {
  std::printf("campaign %s: %s runs of %s done, %s passed", j["name"].get<std::string>().c_str(),
              j["runs_done"].dump().c_str(), j["runs"].dump().c_str(), j["passed"].dump().c_str());
  if (j["success_rate"].is_number())
    std::printf(": success rate %.1f %% (95 %% Wilson interval %.1f-%.1f %%)", 100 * j["success_rate"].get<double>(),
                100 * j["success_rate_95"][0].get<double>(), 100 * j["success_rate_95"][1].get<double>());
  std::printf("\nresults: %s\n", j["store"].get<std::string>().c_str());
  std::printf("%-30s %6s %12s %12s %12s %12s\n", "figure", "n", "p5", "p50", "p95", "max");
  for (auto it = j["percentiles"].begin(); it != j["percentiles"].end(); ++it)
    std::printf("%-30s %6s %12.6g %12.6g %12.6g %12.6g\n", it.key().c_str(), it.value()["n"].dump().c_str(),
                it.value()["p5"].get<double>(), it.value()["p50"].get<double>(), it.value()["p95"].get<double>(),
                it.value()["max"].get<double>());
  std::printf("worst runs:\n");
  for (const auto& w : j["worst_runs"]) {
    std::string broken;
    for (const auto& b : w["broken"]) broken += (broken.empty() ? "" : "; ") + b.get<std::string>();
    std::printf("  run %s: %s%s%s  rerun: %s\n", w["run"].dump().c_str(), w["outcome"].get<std::string>().c_str(),
                broken.empty() ? "" : ", ", broken.c_str(), w["rerun"].get<std::string>().c_str());
  }
}

std::vector<std::string> writeReport(const nlohmann::ordered_json& j, const std::vector<RunRecord>& runs,
                                     const fs::path& dir) {
  fs::create_directories(dir);
  plot::Figures f(dir, "grapple-campaign report");
  // A histogram of each figure, passed and failed runs stacked.
  for (const std::string& key : figureKeys()) {
    plot::Rows rows;
    for (const RunRecord& r : runs)
      if (const auto x = figure(r.summary, key)) rows.push_back({*x, r.passed ? 1.0 : 0.0});
    if (rows.size() < 2) continue;
    const auto [lo, hi] = std::minmax_element(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
    const double width = std::max((*hi)[0] - (*lo)[0], 1e-300) / 20.0;
    const std::string d = f.data("hist_" + key + ".tsv", key + "\tpassed", rows);
    f.draw("hist_" + key, fmt::format(
        "set title '{0}: {1} runs' noenhanced\nset xlabel '{0}' noenhanced\nset ylabel 'runs'\nset style fill solid 0.6 border -1\n"
        "set boxwidth {2:.9g} absolute\nbin(x) = {2:.9g} * floor(x / {2:.9g}) + {2:.9g} / 2\nset autoscale x\n"
        "plot {3} using (bin($1)):($2 > 0.5 ? 1 : 0) smooth frequency with boxes lc rgb '#4477aa' title 'passed', "
        "{3} using (bin($1)):($2 > 0.5 ? 0 : 1) smooth frequency with boxes lc rgb '#cc3311' title 'failed'\n",
        key, rows.size(), width, d));
  }
  // Each figure of interest against each numeric dispersed key, failed runs in red: the peak
  // force, the torque peak, the detumble time, and every figure some run broke a bound of.
  std::vector<std::string> scatterFigures = {"measured_fmax_n", "max_abs_ee_torque_nm", "detumble_time_s"};
  for (const RunRecord& r : runs)
    for (const std::string& b : r.broken)
      for (const std::string& key : figureKeys())
        if (b.rfind(key, 0) == 0 && std::find(scatterFigures.begin(), scatterFigures.end(), key) == scatterFigures.end())
          scatterFigures.push_back(key);
  std::vector<std::string> keys;
  for (const RunRecord& r : runs)
    for (const Value& v : r.values)
      if (v.number && std::find(keys.begin(), keys.end(), v.key) == keys.end()) keys.push_back(v.key);
  const auto fileName = [](std::string s) {
    for (char& ch : s)
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return s;
  };
  for (const std::string& k : keys) {
    for (const std::string& fig : scatterFigures) {
      plot::Rows rows;
      for (const RunRecord& r : runs) {
        const auto y = figure(r.summary, fig);
        for (const Value& v : r.values)
          if (v.key == k && v.number && y) rows.push_back({*v.number, *y, r.passed ? 1.0 : 0.0});
      }
      if (rows.size() < 2) continue;
      const std::string name = fmt::format("scatter_{}_vs_{}", fig, fileName(k));
      const std::string d = f.data(name + ".tsv", k + "\t" + fig + "\tpassed", rows);
      f.draw(name, fmt::format("set title '{1} against {0}' noenhanced\nset xlabel '{0}' noenhanced\nset ylabel '{1}' noenhanced\nset autoscale x\n"
                               "set key outside right top\n"
                               "plot {2} using 1:($3 > 0.5 ? $2 : 1/0) with points pt 7 ps 0.6 lc rgb '#4477aa' title 'passed', "
                               "{2} using 1:($3 > 0.5 ? 1/0 : $2) with points pt 7 ps 0.8 lc rgb '#cc3311' title 'failed'\n",
                               k, fig, d));
    }
  }
  std::ofstream page(dir / "index.html");
  page << "<!doctype html><html><head><meta charset='utf-8'><title>grapple campaign " << html(j["name"].get<std::string>())
       << "</title><style>body{font-family:Helvetica,Arial,sans-serif;max-width:1000px;margin:2em auto}"
          "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
          "td.l,th.l{text-align:left}code{font-size:90%}</style></head><body>\n";
  page << "<h1>Campaign " << html(j["name"].get<std::string>()) << "</h1>\n<p>" << html(j["campaign"].get<std::string>())
       << " on " << html(j["scenario"].get<std::string>()) << "; results: <code>" << html(j["store"].get<std::string>())
       << "</code></p>\n";
  page << fmt::format("<p><b>{} of {} runs passed</b> ({} done)", j["passed"].dump(), j["runs_done"].dump(), j["runs_done"].dump());
  if (j["success_rate"].is_number())
    page << fmt::format(": success rate {:.1f} % (95 % Wilson interval {:.1f}-{:.1f} %)", 100 * j["success_rate"].get<double>(),
                        100 * j["success_rate_95"][0].get<double>(), 100 * j["success_rate_95"][1].get<double>());
  page << ". Outcomes: " << html(j["outcomes"].dump()) << "</p>\n<h2>Percentiles</h2>\n<table><tr><th class='l'>figure</th>"
       << "<th>n</th><th>p5</th><th>p50</th><th>p95</th><th>max</th></tr>\n";
  for (auto it = j["percentiles"].begin(); it != j["percentiles"].end(); ++it)
    page << fmt::format("<tr><td class='l'>{}</td><td>{}</td><td>{:.6g}</td><td>{:.6g}</td><td>{:.6g}</td><td>{:.6g}</td></tr>\n",
                        it.key(), it.value()["n"].dump(), it.value()["p5"].get<double>(), it.value()["p50"].get<double>(),
                        it.value()["p95"].get<double>(), it.value()["max"].get<double>());
  page << "</table>\n<h2>Worst runs</h2>\n<table><tr><th>run</th><th class='l'>outcome</th><th class='l'>broken bounds</th>"
       << "<th class='l'>values</th><th class='l'>rerun</th></tr>\n";
  for (const auto& w : j["worst_runs"]) {
    std::string broken, values;
    for (const auto& b : w["broken"]) broken += (broken.empty() ? "" : "; ") + b.get<std::string>();
    for (auto it = w["values"].begin(); it != w["values"].end(); ++it)
      values += (values.empty() ? "" : ", ") + it.key() + " = " + it.value().dump();
    page << "<tr><td>" << w["run"].dump() << "</td><td class='l'>" << html(w["outcome"].get<std::string>()) << "</td><td class='l'>"
         << html(broken) << "</td><td class='l'>" << html(values) << "</td><td class='l'><code>"
         << html(w["rerun"].get<std::string>()) << "</code></td></tr>\n";
  }
  page << "</table>\n<h2>Figures</h2>\n";
  for (const std::string& name : f.names()) page << "<p><img src='" << name << ".svg' alt='" << name << "' width='960'></p>\n";
  page << "<p>Each figure: <code>NAME.gp</code> re-draws it from <code>data/NAME.tsv</code>.</p></body></html>\n";
  if (!page) throw std::runtime_error("cannot write " + (dir / "index.html").string());
  return f.names();
}

}  // namespace grapple::campaign

// grapple-analyze report, part 3: the review table (JSON) and the page (HTML or Markdown).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "report.hpp"

namespace grapple::analyze {
namespace {

namespace fs = std::filesystem;
using OJ = nlohmann::ordered_json;

std::string cell(const OJ& v);

OJ num(const std::optional<double>& v) { return v ? OJ(*v) : OJ(nullptr); }
OJ fromJson(const OJ& j, const char* key) { return j.is_object() && j.contains(key) ? j[key] : OJ(nullptr); }
OJ fromPlan(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) ? OJ(j[key]) : OJ(nullptr);
}

OJ row(const std::string& quantity, const std::string& unit, OJ predicted, OJ measured, OJ limit = nullptr,
       const std::string& note = "") {
  OJ r;
  r["quantity"] = quantity;
  r["unit"] = unit;
  r["predicted"] = std::move(predicted);
  r["measured"] = std::move(measured);
  r["limit"] = std::move(limit);
  // within: measured <= limit (both numbers), or null when there is no limit to judge
  r["within"] = (r["measured"].is_number() && r["limit"].is_number())
                    ? OJ(r["measured"].get<double>() <= r["limit"].get<double>())
                    : OJ(nullptr);
  r["note"] = note;
  return r;
}

OJ captureSection(const ReportData& d) {
  const mission_log::Observations& ob = d.obs;
  OJ rows = OJ::array();
  rows.push_back(row("integrated effective mass at the touch", "kg", num(ob.predicted_iem_kg), nullptr, nullptr,
                     fmt::format("baseline (plain pseudo-inverse): {} kg", cell(fromPlan(d.capture_plan, "baseline_iem_kg")))));
  rows.push_back(row("peak contact force", "N", num(ob.predicted_fmax_n), num(ob.measured_fmax_n),
                     d.measured["max_contact_force_n"],
                     fmt::format("baseline prediction {} N; measured against predicted {}", cell(fromPlan(d.capture_plan, "baseline_fmax_N")),
                                 d.measured["fmax_error"].is_number()
                                     ? fmt::format("{:+.2f} %", 100.0 * d.measured["fmax_error"].get<double>())
                                     : std::string("-"))));
  rows.push_back(row("contact onset velocity", "m/s", num(ob.predicted_contact_velocity_m_s),
                     num(ob.contact_onset_velocity_m_s)));
  rows.push_back(row("first touch", "s", num(ob.predicted_contact_time_s), num(ob.contact_time_s)));
  rows.push_back(row("contact duration", "s", nullptr, num(ob.contact_duration_s)));
  rows.push_back(row("latch (capture)", "s", nullptr, num(ob.capture_time_s)));
  rows.push_back(row("max |joint torque| during the approach", "N m", nullptr, d.measured["max_approach_joint_torque_nm"]));
  OJ s;
  s["title"] = "Capture (Zhang 2022): effective mass and impact";
  s["rows"] = rows;
  return s;
}

OJ configurationSection(const ReportData& d) {
  OJ s;
  s["title"] = "Capture configuration: baseline vs optimized [deg]";
  OJ rows = OJ::array();
  const nlohmann::json& p = d.capture_plan;
  if (p.is_object() && p.contains("capture_q_rad") && p.contains("baseline_capture_q_rad")) {
    const auto& q = p["capture_q_rad"];
    const auto& qb = p["baseline_capture_q_rad"];
    for (std::size_t i = 0; i < q.size(); ++i) {
      OJ r;
      r["joint"] = i + 1;
      r["baseline_deg"] = i < qb.size() ? OJ(qb[i].get<double>() * 180.0 / M_PI) : OJ(nullptr);
      r["optimized_deg"] = q[i].get<double>() * 180.0 / M_PI;
      rows.push_back(r);
    }
  }
  s["rows"] = rows;
  return s;
}

OJ detumbleSection(const ReportData& d) {
  const mission_log::Observations& ob = d.obs;
  const OJ& m = d.measured;
  OJ rows = OJ::array();
  rows.push_back(row("detumble duration T (plan) / capture to STABILIZED", "s", num(ob.detumble_T_s),
                     m["detumble_time_s"]));
  const Eigen::Vector3d lim = d.scenario->detumble.torque_limit_nm;
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i)
    rows.push_back(row(fmt::format("max |true target torque| {} (from one period after the latch)", axes[i]), "N m",
                       nullptr, m["max_abs_ee_torque_nm"].is_array() ? m["max_abs_ee_torque_nm"][i] : OJ(nullptr),
                       lim[i]));
  rows.push_back(row("latch step target torque (the capture impulse, apart)", "N m", nullptr,
                     m["latch_peak_ee_torque_nm"]));
  rows.push_back(row("max base rate after the capture", "rad/s", nullptr, m["max_base_rate_rad_s"]));
  rows.push_back(row(fmt::format("max base rate from {} s after the latch", mission_log::kSettleAfterLatchS), "rad/s",
                     nullptr, m["max_base_rate_settled_rad_s"]));
  rows.push_back(row("max end-effector position error while detumbling", "m", nullptr, m["max_ee_pos_err_m"]));
  rows.push_back(row("max end-effector attitude error while detumbling", "-", nullptr, m["max_ee_att_err"]));
  rows.push_back(row("final target rate", "rad/s", nullptr, m["final_target_rate_rad_s"],
                     d.scenario->detumble.stop_rate_rad_s));
  OJ s;
  s["title"] = "Detumbling (Wang et al. 2018): torques, base attitude, tracking";
  s["rows"] = rows;
  return s;
}

OJ runSection(const ReportData& d) {
  const OJ& sum = d.launcher_summary;
  OJ rows = OJ::array();
  rows.push_back(row("simulated time", "s", nullptr, sum.is_object() ? fromJson(sum, "sim_time_s") : OJ(d.end_time_s)));
  rows.push_back(row("wall time", "s", nullptr, fromJson(sum, "wall_time_s")));
  rows.push_back(row("steps", "-", nullptr, fromJson(sum, "steps")));
  const OJ profile = fromJson(sum, "profile");
  rows.push_back(row("steps per second (lockstep)", "1/s", nullptr, fromJson(profile, "steps_per_s")));
  rows.push_back(row("samples logged", "-", nullptr, d.run.samples_logged ? OJ(*d.run.samples_logged) : OJ(nullptr)));
  rows.push_back(row("samples lost", "-", nullptr, fromJson(sum, "samples_lost")));
  OJ s;
  s["title"] = "Run and timings";
  s["rows"] = rows;
  return s;
}

std::string cell(const OJ& v) {
  if (v.is_null()) return "-";
  if (v.is_number_float()) {
    const double x = v.get<double>();
    return (x != 0.0 && (std::abs(x) < 1e-3 || std::abs(x) >= 1e5)) ? fmt::format("{:.4e}", x) : fmt::format("{:.6g}", x);
  }
  if (v.is_array()) {
    std::string s;
    for (const auto& e : v) s += (s.empty() ? "" : ", ") + cell(e);
    return s;
  }
  if (v.is_object()) {  // {"plant": "cyclonedds", ...} -> "plant cyclonedds, ..."
    std::string s;
    for (auto it = v.begin(); it != v.end(); ++it) s += (s.empty() ? "" : ", ") + it.key() + " " + cell(it.value());
    return s;
  }
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string html(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string figureCaption(const std::string& name) {
  if (name == "contact_force") return "Contact force at the capture impact: the plant's sub-steps and the reduced model's exact prediction (eq. 16) at the plan's IEM and contact velocity. The plan's IEM is that of the target estimate (the scenario's estimate offset), the plant's impact that of the true target.";
  if (name == "approach") return "Approach: end-effector distance to the grasp point and end-effector speed.";
  if (name == "target_rate") return "Target angular rate (log scale) with the stop threshold.";
  if (name == "base_rate") return "Base angular rate (log scale).";
  if (name == "target_torque") return "True target torque per axis (Euler, target frame) against the detumble torque limits.";
  if (name == "joints") return "Joint angles against their URDF limits.";
  if (name == "tracking") return "End-effector tracking errors against the detumble plan's rigid-grasp reference.";
  return name;
}

std::string htmlPage(const ReportData& d, const OJ& table, const std::vector<std::string>& figures) {
  const std::string name = d.scenario ? d.scenario->name : "mission";
  std::string h = fmt::format(R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>grapple report: {0}</title>
<style>
body {{ font-family: Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 1000px; color: #222; }}
h1 {{ font-size: 1.5em; }} h2 {{ font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }}
table {{ border-collapse: collapse; margin: 0.5em 0; font-size: 0.92em; }}
th, td {{ border: 1px solid #ccc; padding: 3px 8px; text-align: left; vertical-align: top; }}
th {{ background: #f2f2f2; }} td.num {{ text-align: right; font-family: monospace; }}
.ok {{ color: #1a7f37; }} .over {{ color: #c62828; font-weight: bold; }}
.outcome {{ font-size: 1.2em; font-weight: bold; }} figure {{ margin: 1em 0; }} figcaption {{ font-size: 0.9em; color: #555; }}
img {{ max-width: 100%; border: 1px solid #eee; }} .notes li {{ color: #8a5a00; }}
</style></head><body>
<h1>grapple mission report: {0}</h1>
)",
                              html(name));
  const OJ& run = table["run"];
  h += fmt::format("<p class=\"outcome\">{} <span style=\"font-weight:normal\">{}</span></p>\n", html(cell(table["outcome"])),
                   html(cell(table["reason"])));
  h += "<table>\n";
  for (auto it = run.begin(); it != run.end(); ++it)
    h += fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", html(it.key()), html(cell(it.value())));
  h += "</table>\n";
  if (!table["notes"].empty()) {
    h += "<ul class=\"notes\">\n";
    for (const auto& n : table["notes"]) h += "<li>" + html(n.get<std::string>()) + "</li>\n";
    h += "</ul>\n";
  }
  for (const auto& s : table["sections"]) {
    h += "<h2>" + html(s["title"].get<std::string>()) + "</h2>\n<table>\n";
    if (s["rows"].empty()) {
      h += "<tr><td>none in this run</td></tr>\n";
    } else if (s["rows"][0].contains("joint")) {
      h += "<tr><th>joint</th><th>baseline</th><th>optimized</th></tr>\n";
      for (const auto& r : s["rows"])
        h += fmt::format("<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n", cell(r["joint"]),
                         cell(r["baseline_deg"]), cell(r["optimized_deg"]));
    } else {
      h += "<tr><th>quantity</th><th>unit</th><th>predicted / plan</th><th>measured</th><th>limit</th><th>note</th></tr>\n";
      for (const auto& r : s["rows"]) {
        std::string measured = html(cell(r["measured"]));
        if (r["within"].is_boolean())
          measured = fmt::format("<span class=\"{}\">{}</span>", r["within"].get<bool>() ? "ok" : "over", measured);
        h += fmt::format("<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td></tr>\n",
                         html(cell(r["quantity"])), html(cell(r["unit"])), html(cell(r["predicted"])), measured,
                         html(cell(r["limit"])), html(cell(r["note"])));
      }
    }
    h += "</table>\n";
  }
  h += "<h2>Figures</h2>\n";
  for (const std::string& f : figures)
    h += fmt::format("<figure><img src=\"{0}.svg\" alt=\"{0}\"><figcaption>{1} (<a href=\"{0}.png\">PNG</a>, "
                     "<a href=\"{0}.gp\">gnuplot script</a>)</figcaption></figure>\n",
                     f, html(figureCaption(f)));
  h += fmt::format("<p style=\"font-size:0.8em;color:#777\">Made by grapple-analyze report from {} alone; the "
                   "figures' data are in data/.</p>\n</body></html>\n",
                   html(d.log_path));
  return h;
}

std::string mdPage(const ReportData& d, const OJ& table, const std::vector<std::string>& figures) {
  std::string m = fmt::format("# grapple mission report: {}\n\n**{}** {}\n\n", d.scenario ? d.scenario->name : "mission",
                              cell(table["outcome"]), cell(table["reason"]));
  m += "| | |\n|---|---|\n";
  for (auto it = table["run"].begin(); it != table["run"].end(); ++it)
    m += fmt::format("| {} | {} |\n", it.key(), cell(it.value()));
  for (const auto& n : table["notes"]) m += "\n* " + n.get<std::string>();
  m += "\n";
  for (const auto& s : table["sections"]) {
    m += "\n## " + s["title"].get<std::string>() + "\n\n";
    if (s["rows"].empty()) {
      m += "none in this run\n";
    } else if (s["rows"][0].contains("joint")) {
      m += "| joint | baseline | optimized |\n|---|---|---|\n";
      for (const auto& r : s["rows"])
        m += fmt::format("| {} | {} | {} |\n", cell(r["joint"]), cell(r["baseline_deg"]), cell(r["optimized_deg"]));
    } else {
      m += "| quantity | unit | predicted / plan | measured | limit | note |\n|---|---|---|---|---|---|\n";
      for (const auto& r : s["rows"]) {
        std::string measured = cell(r["measured"]);
        if (r["within"].is_boolean() && !r["within"].get<bool>()) measured = "**" + measured + " (over)**";
        m += fmt::format("| {} | {} | {} | {} | {} | {} |\n", cell(r["quantity"]), cell(r["unit"]), cell(r["predicted"]),
                         measured, cell(r["limit"]), cell(r["note"]));
      }
    }
  }
  m += "\n## Figures\n";
  for (const std::string& f : figures) m += fmt::format("\n![{0}]({0}.png)\n\n*{1}*\n", f, figureCaption(f));
  return m;
}

}  // namespace

nlohmann::ordered_json reportTable(const ReportData& d) {
  OJ t;
  t["outcome"] = d.outcome;
  t["reason"] = d.reason;
  OJ run;
  run["scenario"] = d.scenario ? d.scenario->name : "";
  run["log"] = d.log_path;
  run["run_id"] = d.run.run_id;
  run["dds"] = d.launcher_summary.is_object() && d.launcher_summary.contains("dds") ? d.launcher_summary["dds"]
                                                                                     : OJ({{"logger", d.run.vendor}});
  run["domain"] = d.run.domain;
  run["host"] = d.run.host;
  run["grapple_version"] = d.run.grapple_version;
  run["state_digest"] = fromJson(d.launcher_summary, "state_digest");  // the plant's
  run["state_digest_of_log"] = d.state_digest_of_log;                  // recomputed from the log
  run["log_closed_cleanly"] = d.run.clean_shutdown;
  t["run"] = run;
  t["notes"] = d.notes;
  OJ sections = OJ::array();
  sections.push_back(captureSection(d));
  sections.push_back(configurationSection(d));
  if (d.scenario && d.scenario->has_detumble) sections.push_back(detumbleSection(d));
  sections.push_back(runSection(d));
  t["sections"] = sections;
  t["summary"] = d.measured;  // the summary's measured keys, recomputed from this log
  // Every recomputed key against the launcher's summary stored in the log (when there is one).
  OJ mismatches = OJ::array();
  if (d.launcher_summary.is_object()) {
    for (auto it = d.measured.begin(); it != d.measured.end(); ++it)
      if (!d.launcher_summary.contains(it.key()) || d.launcher_summary[it.key()] != it.value())
        mismatches.push_back(it.key());
  }
  t["summary_mismatches"] = d.launcher_summary.is_object() ? mismatches : OJ(nullptr);
  return t;
}

std::string writePage(const ReportData& d, const nlohmann::ordered_json& table, const std::vector<std::string>& figures,
                      const std::string& out_dir, const std::string& format) {
  const fs::path p = fs::path(out_dir) / (format == "md" ? "report.md" : "report.html");
  std::ofstream out(p);
  out << (format == "md" ? mdPage(d, table, figures) : htmlPage(d, table, figures));
  if (!out) throw std::runtime_error("cannot write " + p.string());
  return p.string();
}

}  // namespace grapple::analyze

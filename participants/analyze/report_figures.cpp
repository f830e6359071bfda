// grapple-analyze report, part 2: the figures, drawn by gnuplot (SVG and PNG) from data files
// written beside them (report.hpp). No plotting by hand: we write the data and a gnuplot script
// per figure, and keep both in the output folder so a reader can re-draw or adapt them.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "gnuplot.hpp"
#include "report.hpp"

namespace grapple::analyze {
namespace {

namespace fs = std::filesystem;
using plot::Figures;
using plot::gpQuote;

// Phase changes as dashed verticals, named above the plot (every time axis shows the
// timeline). Marks outside [x_min, x_max] are left out; marks closer than 3 % of the axis are
// named together ("CONTACT / CAPTURED / DETUMBLING" within a few milliseconds of each other).
std::string phaseMarks(const ReportData& d, double x_min, double x_max, double t0 = 0.0, double scale = 1.0,
                       bool labels = true) {
  std::string s = labels ? "set tmargin 5\n" : "";
  const double span = std::max(x_max - x_min, 1e-12);
  const double close = 0.03 * span;
  const double per_char = 0.0068 * span;  // font 8 on a 960 px figure
  struct Label {
    std::string text;
    double x;
  };
  std::vector<Label> out;
  for (const PhaseMark& m : d.phases) {
    const double x = (m.t_s - t0) * scale;
    if (x < x_min - 1e-12 || x > x_max + 1e-12) continue;
    s += fmt::format("set arrow from {0:.9g}, graph 0 to {0:.9g}, graph 1 nohead dt 3 lw 1 lc rgb '#999999' back\n", x);
    if (!out.empty() && x - out.back().x < close) out.back().text += " / " + m.name;
    else out.push_back({m.name, x});
  }
  if (!labels) return s;
  // Two rows: a label that would run into the one before it goes to the other row; a label
  // that would run past the right border ends at its line instead of starting there.
  double row_end[2] = {-1e300, -1e300};
  for (const Label& l : out) {
    const double width = per_char * static_cast<double>(l.text.size());
    const bool right = l.x + width > x_max;
    const double start = right ? l.x - width : l.x;
    const int row = start > row_end[0] ? 0 : (start > row_end[1] ? 1 : 0);
    row_end[row] = start + width + per_char;
    s += fmt::format("set label {} at {:.9g}, graph {} {} font ',8' tc rgb '#555555'\n", gpQuote(l.text), l.x,
                     row == 0 ? "1.03" : "1.10", right ? "right" : "left");
  }
  return s;
}

double firstT(const Rows& r) { return r.empty() ? 0.0 : r.front()[0]; }
double lastT(const Rows& r) { return r.empty() ? 0.0 : r.back()[0]; }

void contactFigure(const ReportData& d, Figures& f) {
  if (d.model_force.empty() && d.traces.empty()) return;
  std::string body = "set title 'Contact force at the capture impact'\nset xlabel 'time from first touch [ms]'\n"
                     "set ylabel 'normal force [N]'\n";
  std::string plots;
  Rows model;
  for (const auto& r : d.model_force) model.push_back({r[0] * 1e3, r[1]});
  if (!model.empty()) {
    const std::string m = f.data("contact_model.tsv", "t_ms\tforce_N (reduced model, eq. 16, at the plan's IEM and v0)", model);
    plots += fmt::format("{} using 1:2 with lines lw 2 dt 2 lc rgb '#d62728' title 'model (plan: IEM {:.3g} kg, v0 {:.3g} m/s)'",
                         m, d.obs.predicted_iem_kg.value_or(0.0), d.obs.predicted_contact_velocity_m_s.value_or(0.0));
  }
  if (!d.model_force_measured_v0.empty()) {
    Rows mv;
    for (const auto& r : d.model_force_measured_v0) mv.push_back({r[0] * 1e3, r[1]});
    const std::string m = f.data("contact_model_measured_v0.tsv", "t_ms\tforce_N (reduced model at the plan's IEM and the measured v0)", mv);
    plots += fmt::format("{}{} using 1:2 with lines lw 1.5 dt 4 lc rgb '#9467bd' title 'model at the measured v0 {:.4g} m/s'",
                         plots.empty() ? "" : ", ", m, d.obs.contact_onset_velocity_m_s.value_or(0.0));
  }
  for (const ContactTraceSeries& tr : d.traces) {
    if (tr.contact_id != 1 || tr.rows.empty()) continue;
    Rows rows;
    for (const auto& r : tr.rows) rows.push_back({r[0] * 1e3, r[3], r[1], r[2]});
    const std::string m = f.data("contact_trace.tsv", "t_ms\tforce_N\tpenetration_m\trate_m_s (plant sub-steps)", rows);
    plots += fmt::format("{}{} using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'plant (sub-steps)'",
                         plots.empty() ? "" : ", ", m);
    if (tr.ended_by_latch) {
      body += fmt::format("set arrow from {0:.9g}, graph 0 to {0:.9g}, graph 1 nohead dt 3 lc rgb '#999999'\n"
                          "set label 'latch' at {0:.9g}, graph 0.98 rotate by 90 right font ',8' tc rgb '#777777' offset 0.8,0\n",
                          tr.rows.back()[0] * 1e3);
    }
  }
  if (d.traces.empty() && d.obs.measured_fmax_n) {  // no trace: the measured peak as a level
    plots += fmt::format("{}{:.9g} with lines lw 1 lc rgb '#1f77b4' title 'plant peak (contact event)'",
                         plots.empty() ? "" : ", ", *d.obs.measured_fmax_n);
  }
  if (d.obs.predicted_fmax_n)
    plots += fmt::format(", {:.9g} with lines lw 1 dt 3 lc rgb '#2ca02c' title 'predicted peak {:.4g} N'",
                         *d.obs.predicted_fmax_n, *d.obs.predicted_fmax_n);
  body += "set key bottom center\nplot " + plots + "\n";
  f.draw("contact_force", body);
}

void approachFigure(const ReportData& d, Figures& f) {
  if (d.approach.empty()) return;
  const std::string m = f.data("approach.tsv", "t_s\tdistance_m\tee_speed_m_s", d.approach);
  std::string body = "set title 'Approach: end-effector to grasp point'\nset xlabel 'sim time [s]'\n"
                     "set ylabel 'distance [m]'\nset y2label 'end-effector speed [m/s]'\nset ytics nomirror\nset y2tics\n";
  body += phaseMarks(d, firstT(d.approach), lastT(d.approach));
  body += fmt::format("plot {0} using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'distance', "
                      "{0} using 1:3 axes x1y2 with lines lw 1.5 lc rgb '#ff7f0e' title 'speed'\n",
                      m);
  f.draw("approach", body);
}

void rateFigures(const ReportData& d, Figures& f) {
  if (!d.target_rate.empty()) {
    Rows rows;
    for (const auto& r : d.target_rate) rows.push_back({r[0], std::max(r[1], 1e-9)});
    const std::string m = f.data("target_rate.tsv", "t_s\ttarget_rate_rad_s (floored at 1e-9 for the log axis)", rows);
    std::string body = "set title 'Target angular rate'\nset xlabel 'sim time [s]'\nset ylabel '|{/Symbol w}_T| [rad/s]'\n"
                       "set logscale y\nset format y '10^{%T}'\n";
    body += phaseMarks(d, firstT(rows), lastT(rows));
    const double stop = d.scenario ? d.scenario->detumble.stop_rate_rad_s : 0.0;
    body += fmt::format("plot {} using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'target rate'", m);
    if (stop > 0) body += fmt::format(", {:.9g} with lines dt 2 lc rgb '#d62728' title 'stop threshold {:.3g} rad/s'", stop, stop);
    f.draw("target_rate", body + "\n");
  }
  if (!d.base_rate.empty()) {
    Rows rows;
    for (const auto& r : d.base_rate) rows.push_back({r[0], std::max(r[1], 1e-9)});
    const std::string m = f.data("base_rate.tsv", "t_s\tbase_rate_rad_s (floored at 1e-9 for the log axis)", rows);
    std::string body = "set title 'Base angular rate'\nset xlabel 'sim time [s]'\nset ylabel '|{/Symbol w}_B| [rad/s]'\n"
                       "set logscale y\nset format y '10^{%T}'\n";
    body += phaseMarks(d, firstT(rows), lastT(rows));
    body += fmt::format("plot {} using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'base rate'\n", m);
    f.draw("base_rate", body);
  }
}

void torqueFigure(const ReportData& d, Figures& f) {
  if (d.target_torque.empty() || !d.scenario || !d.scenario->has_detumble) return;
  const std::string m = f.data("target_torque.tsv", "t_s\ttau_x_Nm\ttau_y_Nm\ttau_z_Nm (true target, Euler)", d.target_torque);
  std::string body = "set title 'True target torque per axis (target frame) against the limits'\n"
                     "set xlabel 'sim time [s]'\nset ylabel 'torque [N m]'\n";
  body += phaseMarks(d, firstT(d.target_torque), lastT(d.target_torque));
  const Eigen::Vector3d lim = d.scenario->detumble.torque_limit_nm;
  const double ymax = 1.3 * lim.maxCoeff();
  body += fmt::format("set yrange [{:.9g}:{:.9g}]\n", -ymax, ymax);
  const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c"};
  const char* axes[] = {"x", "y", "z"};
  std::string plots;
  for (int i = 0; i < 3; ++i)
    plots += fmt::format("{}{} using 1:{} with lines lw 1.5 lc rgb '{}' title '{{/Symbol t}}_{}'", i ? ", " : "", m, i + 2,
                         colors[i], axes[i]);
  if (lim[0] == lim[1] && lim[1] == lim[2]) {
    plots += fmt::format(", {0:.9g} with lines dt 2 lw 1.5 lc rgb '#d62728' title 'limit {0:.3g} N m', "
                         "-{0:.9g} with lines dt 2 lw 1.5 lc rgb '#d62728' notitle",
                         lim[0]);
  } else {
    for (int i = 0; i < 3; ++i)
      plots += fmt::format(", {0:.9g} with lines dt 2 lc rgb '{1}' title 'limit {2} {0:.3g} N m', "
                           "-{0:.9g} with lines dt 2 lc rgb '{1}' notitle",
                           lim[i], colors[i], axes[i]);
  }
  body += "set key bottom right\nplot " + plots + "\n";
  f.draw("target_torque", body);
}

void jointsFigure(const ReportData& d, Figures& f) {
  if (d.joints_deg.empty() || !d.scenario) return;
  const model::Model& model = *d.scenario->robot.model;
  const int n = static_cast<int>(d.joints_deg.front().size()) - 1;
  const std::string m = f.data("joints.tsv", "t_s\tq_1_deg ... q_n_deg", d.joints_deg);
  const int cols = n > 3 ? 2 : 1;
  const int rows = (n + cols - 1) / cols;
  std::string body = fmt::format("set terminal svg size 960,{} dynamic enhanced font 'Helvetica,11' background rgb 'white'\n"
                                 "set output 'joints.svg'\nset grid lc rgb '#dddddd'\nset autoscale xfix\nset ytics 90\nset multiplot layout {},{} title 'Joint angles against their limits'\n",
                                 200 * rows + 60, rows, cols);
  // A multiplot cannot be replotted: the panels are written once per terminal.
  std::string panels;
  for (int j = 0; j < n; ++j) {
    const double lo = model.jointLowerLimits_rad()[j] * 180.0 / 3.14159265358979323846;
    const double hi = model.jointUpperLimits_rad()[j] * 180.0 / 3.14159265358979323846;
    panels += fmt::format("set title 'joint {}' font ',10'\nset ylabel 'deg'\n", j + 1);
    panels += (j >= n - cols) ? "set xlabel 'sim time [s]'\n" : "unset xlabel\n";
    panels += "unset arrow\nunset label\n" + phaseMarks(d, firstT(d.joints_deg), lastT(d.joints_deg), 0.0, 1.0, false);
    panels += fmt::format("plot {} using 1:{} with lines lw 1.5 lc rgb '#1f77b4' notitle", m, j + 2);
    if (std::isfinite(lo)) panels += fmt::format(", {:.9g} with lines dt 2 lc rgb '#d62728' notitle", lo);
    if (std::isfinite(hi)) panels += fmt::format(", {:.9g} with lines dt 2 lc rgb '#d62728' notitle", hi);
    panels += "\n";
  }
  body += "set key off\n" + panels + "unset multiplot\n";
  body += fmt::format("set terminal pngcairo size 960,{} enhanced font 'Helvetica,10' background rgb 'white'\n"
                      "set output 'joints.png'\nset multiplot layout {},{} title 'Joint angles against their limits'\n",
                      200 * rows + 60, rows, cols);
  body += panels + "unset multiplot\nunset output\n";
  f.draw("joints", body, true);
}

void trackingFigure(const ReportData& d, Figures& f) {
  if (d.tracking.empty()) return;
  const std::string m = f.data("tracking.tsv", "t_s\tposition_error_m\tattitude_error", d.tracking);
  std::string body = "set title 'End-effector tracking error while detumbling'\nset xlabel 'sim time [s]'\n"
                     "set ylabel 'position error [m]'\nset y2label 'attitude error [-]'\nset ytics nomirror\nset y2tics\n"
                     "set format y '%.1e'\nset format y2 '%.1e'\n";
  body += phaseMarks(d, firstT(d.tracking), lastT(d.tracking));
  body += fmt::format("plot {0} using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'position', "
                      "{0} using 1:3 axes x1y2 with lines lw 1.5 lc rgb '#ff7f0e' title 'attitude'\n",
                      m);
  f.draw("tracking", body);
}

}  // namespace

std::vector<std::string> drawFigures(const ReportData& data, const std::string& out_dir) {
  Figures f(out_dir, "grapple-analyze report");
  contactFigure(data, f);
  approachFigure(data, f);
  rateFigures(data, f);
  torqueFigure(data, f);
  jointsFigure(data, f);
  trackingFigure(data, f);
  return f.names();
}

}  // namespace grapple::analyze

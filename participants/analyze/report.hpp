// grapple-analyze report: from a mission's SQLite log alone (its scenario and robot are in the
// log's `sources` table, the launcher's summary in `summary`), the table and figures a GNC
// engineer puts in a review (docs/report.md). The measurements come from
// grapple_mission_log's MissionObserver, the same code that makes grapple-launch's summary.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "grapple/mission_log/log_file.hpp"
#include "grapple/mission_log/mission_observer.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::analyze {

// A time series: each row is (t, y1, y2, ...).
using Rows = std::vector<std::vector<double>>;

struct PhaseMark {
  double t_s = 0.0;
  std::string name;
};

struct ContactTraceSeries {
  int contact_id = 0;
  double start_time_s = 0.0;
  bool ended_by_latch = false;
  Rows rows;  // t from first touch [s], d [m], d_dot [m/s], F [N]
};

// Everything the report shows, read from one log.
struct ReportData {
  std::string log_path;
  mission_log::RunRow run;
  nlohmann::ordered_json launcher_summary;  // null: no launcher wrote one
  nlohmann::ordered_json measured;          // mission::addMeasuredKeys of this log
  std::string outcome, reason;
  bool outcome_from_summary = false;
  std::string state_digest_of_log;  // recomputed from the logged states (mission_log/state_digest.hpp)
  std::vector<std::string> notes;  // what the reader should know (unclean log, no summary...)
  std::optional<scenario::Scenario> scenario;
  mission_log::Observations obs;
  nlohmann::json capture_plan, detumble_plan;  // the flown plans' payloads (null: none)
  std::vector<PhaseMark> phases;               // the controller's phase changes
  double end_time_s = 0.0;                     // the last logged sim time
  Rows approach;      // t, distance ee -> grasp point [m], ee speed [m/s] (until the capture)
  Rows target_rate;   // t, |w_T| [rad/s]
  Rows base_rate;     // t, |w_B| [rad/s]
  Rows target_torque; // t, tau_x, tau_y, tau_z [N m] (true target, from the capture on)
  Rows joints_deg;    // t, q_1 ... q_n [deg]
  Rows tracking;      // t, position error [m], attitude error [-] (while detumbling)
  std::vector<ContactTraceSeries> traces;  // grapple/contact_trace (empty in older logs)
  Rows model_force;   // the reduced model's exact impact: t from touch [s], F [N]
  Rows model_force_measured_v0;  // the same at the plant's measured onset velocity
};

// Reads the log (throws mission_log::LogFileError or std::runtime_error with a clear message).
ReportData readReport(const std::string& log_path);

// Draws the figures into out_dir with gnuplot (SVG and PNG each); returns their base names.
std::vector<std::string> drawFigures(const ReportData& data, const std::string& out_dir);

// The review table as JSON (sections of rows: quantity, predicted, measured, bound, unit).
nlohmann::ordered_json reportTable(const ReportData& data);

// The page (HTML or Markdown) holding the table and the figures; returns its path.
std::string writePage(const ReportData& data, const nlohmann::ordered_json& table,
                      const std::vector<std::string>& figures, const std::string& out_dir,
                      const std::string& format);

}  // namespace grapple::analyze

// grapple-analyze report, part 1: the log read into ReportData (report.hpp).
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "grapple/bus/topics.hpp"
#include "grapple/contact/impact.hpp"
#include "grapple/mission_log/state_digest.hpp"
#include "grapple/mission/summary_keys.hpp"
#include "grapple/participant/convert.hpp"
#include "report.hpp"

namespace grapple::analyze {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// Removes a folder tree when it goes out of scope.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string templ = (fs::temp_directory_path() / "grapple-report-XXXXXX").string();
    if (!::mkdtemp(templ.data())) throw std::runtime_error("cannot create a temporary folder for the scenario");
    path = templ;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

// The scenario as the run had it: its YAML and URDF from the log's sources, laid out in a
// temporary folder as they were relative to each other (the YAML names its URDF relatively).
scenario::Scenario scenarioOf(const mission_log::LogFile& log) {
  if (log.scenarioText().empty()) {
    const std::string& p = log.run().scenario_path;
    if (!p.empty() && fs::is_regular_file(p)) return scenario::loadScenario(p);
    if (p.empty())
      throw std::runtime_error(fmt::format("log {}: names no scenario (its logger ran without --scenario): "
                                           "nothing to judge the run against",
                                           log.path()));
    throw std::runtime_error(fmt::format(
        "log {}: holds no scenario text (written by a logger before the sources table) and its scenario file "
        "'{}' is not here",
        log.path(), p));
  }
  TempDir tmp;
  const fs::path scenario_src(log.scenarioSourcePath());
  fs::path rel = fs::path(log.robotUrdfSourcePath()).lexically_relative(scenario_src.parent_path());
  int ups = 0;
  for (const fs::path& part : rel)
    if (part == "..") ++ups;
  fs::path dir = tmp.path;
  for (int i = 0; i <= ups; ++i) dir /= "s" + std::to_string(i);
  const fs::path yaml = dir / scenario_src.filename();
  writeFile(yaml, log.scenarioText());
  if (!log.robotUrdfText().empty() && !rel.empty()) writeFile((dir / rel).lexically_normal(), log.robotUrdfText());
  try {
    return scenario::loadScenarioFromString(log.scenarioText(), yaml.string());
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("log {}: its scenario does not load: {}", log.path(), e.what()));
  }
}

// The figures' state series, fed by the observer's state hooks (each plant state once, in the
// pass that measures the summary's figures: the log's states are parsed once for both).
class StateSeries {
 public:
  void robot(const msg::RobotState& m) {
    StepRow& s = steps_[m.header.step];
    s.robot = true;
    s.t = m.header.sim_time_s;
    s.ee = participant::vec(m.ee_pose_I.position_m);
    s.ee_speed = participant::vec(m.ee_twist_I.linear_m_s).norm();
    s.base_rate = participant::vec(m.base_twist_I.angular_rad_s).norm();
    s.q.clear();
    for (double q : m.q_rad) s.q.push_back(q * kRadToDeg);
  }
  void target(const msg::TargetState& m) {
    StepRow& s = steps_[m.header.step];
    s.target = true;
    s.t = m.header.sim_time_s;
    s.grasp = participant::vec(m.grasp_pose_I.position_m);
    s.target_rate = participant::vec(m.twist_I.angular_rad_s).norm();
    s.torque = participant::vec(m.euler_torque_T_Nm);
  }
  // The rows of d's series, in step order.
  void into(ReportData& d) const {
    const std::optional<double> capture = d.obs.capture_time_s;
    for (const auto& [step, s] : steps_) {
      d.end_time_s = std::max(d.end_time_s, s.t);
      if (s.robot) {
        d.base_rate.push_back({s.t, s.base_rate});
        std::vector<double> row{s.t};
        row.insert(row.end(), s.q.begin(), s.q.end());
        d.joints_deg.push_back(std::move(row));
      }
      if (s.target) {
        d.target_rate.push_back({s.t, s.target_rate});
        if (capture && s.t >= *capture) d.target_torque.push_back({s.t, s.torque.x(), s.torque.y(), s.torque.z()});
      }
      if (s.robot && s.target && (!capture || s.t <= *capture + 1.0))
        d.approach.push_back({s.t, (s.ee - s.grasp).norm(), s.ee_speed});
    }
  }

 private:
  struct StepRow {
    bool robot = false, target = false;
    double t = 0.0;
    Eigen::Vector3d ee = Eigen::Vector3d::Zero(), grasp = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
    double ee_speed = 0.0, base_rate = 0.0, target_rate = 0.0;
    std::vector<double> q;
  };
  std::map<unsigned long long, StepRow> steps_;
};

void readEventsAndPlans(const mission_log::LogFile& log, ReportData& d) {
  bool captured = false;
  std::string last_phase;
  log.forEachSample({bus::kCapturePlan.name, bus::kCaptureEvent.name, bus::kDetumblePlan.name,
                     bus::kMissionStatus.name, "grapple/contact_trace"},
                    [&](const mission_log::SampleRow& row) {
                      const json j = json::parse(row.payload);
                      if (row.topic == bus::kCapturePlan.name) {
                        if (!captured) d.capture_plan = j;  // the plan the approach flew
                      } else if (row.topic == bus::kCaptureEvent.name) {
                        captured = true;
                      } else if (row.topic == bus::kDetumblePlan.name) {
                        if (j.value("rejected_reason", std::string()).empty()) d.detumble_plan = j;
                      } else if (row.topic == bus::kMissionStatus.name) {
                        if (row.writer_id.rfind("controller", 0) != 0) return;
                        const std::string phase = j.value("phase", std::string());
                        if (phase != last_phase) d.phases.push_back({row.sim_time_s, phase});
                        last_phase = phase;
                      } else {
                        ContactTraceSeries tr;
                        tr.contact_id = j.value("contact_id", 0);
                        tr.start_time_s = j.value("start_time_s", 0.0);
                        tr.ended_by_latch = j.value("ended_by_latch", false);
                        const json &t = j.at("t_s"), &dd = j.at("penetration_m"), &rate = j.at("penetration_rate_m_s"),
                                   &f = j.at("force_N");
                        for (std::size_t i = 0; i < t.size(); ++i)
                          tr.rows.push_back({t[i].get<double>() - tr.start_time_s, dd[i].get<double>(),
                                             rate[i].get<double>(), f[i].get<double>()});
                        d.traces.push_back(std::move(tr));
                      }
                    });
}

void modelImpact(ReportData& d) {
  if (!d.obs.predicted_iem_kg || !d.obs.predicted_contact_velocity_m_s || !d.scenario) return;
  if (!(*d.obs.predicted_iem_kg > 0.0) || !(*d.obs.predicted_contact_velocity_m_s > 0.0)) return;
  contact::ImpactOptions opt;
  opt.steps_per_time_scale = 2000;
  opt.trace_every_steps = 20;
  const contact::ImpactResult r =
      contact::integrateImpact(d.scenario->contact.law, *d.obs.predicted_iem_kg, *d.obs.predicted_contact_velocity_m_s, opt);
  for (const contact::ImpactPoint& p : r.trace) d.model_force.push_back({p.t_s, p.force_n});
  // The same law and IEM at the velocity the plant measured at the touch: what is left between
  // this curve and the plant's is the multibody plant against the one-body model.
  if (d.obs.contact_onset_velocity_m_s && *d.obs.contact_onset_velocity_m_s > 0.0) {
    const contact::ImpactResult rm =
        contact::integrateImpact(d.scenario->contact.law, *d.obs.predicted_iem_kg, *d.obs.contact_onset_velocity_m_s, opt);
    for (const contact::ImpactPoint& p : rm.trace) d.model_force_measured_v0.push_back({p.t_s, p.force_n});
  }
}

void judgeOutcome(const mission_log::LogFile& log, ReportData& d) {
  if (!log.summaryJson().empty()) {
    d.launcher_summary = nlohmann::ordered_json::parse(log.summaryJson());
    d.outcome = d.launcher_summary.value("outcome", std::string("?"));
    d.reason = d.launcher_summary.value("reason", std::string());
    d.outcome_from_summary = true;
  } else {
    d.notes.push_back("no launcher summary in the log (the run was not started by grapple-launch, or the launcher "
                      "was killed): the outcome is the controller's last phase");
    if (d.obs.plant_safe) {
      d.outcome = "SAFE";
      d.reason = d.obs.plant_safe_reason;
    } else if (d.obs.terminal) {
      d.outcome = msg::phaseName(d.obs.phase);
      d.reason = d.obs.phase_reason;
    } else {
      d.outcome = "INCOMPLETE";
      d.reason = fmt::format("the log ends at t = {:.3f} s in phase {} without a terminal phase", d.end_time_s,
                             msg::phaseName(d.obs.phase));
    }
  }
  if (!d.run.clean_shutdown)
    d.notes.push_back(fmt::format("the logger did not close this log (killed, or still running): the report covers "
                                  "what it holds, up to t = {:.3f} s",
                                  d.end_time_s));
  if (d.run.samples_lost && *d.run.samples_lost > 0)
    d.notes.push_back(fmt::format("the logger counted {} samples lost (table seq_gaps)", *d.run.samples_lost));
  if (d.traces.empty() && d.obs.contact_time_s)
    d.notes.push_back("no grapple/contact_trace in the log: the contact figure shows the model and the measured peak only");
}

}  // namespace

ReportData readReport(const std::string& log_path) {
  const mission_log::LogFile log(log_path);
  ReportData d;
  d.log_path = log_path;
  d.run = log.run();
  d.scenario.emplace(scenarioOf(log));
  mission_log::MissionObserver observer(*d.scenario);
  observer.on_tracking = [&](const mission_log::TrackingSample& s) {
    d.tracking.push_back({s.t_s, s.pos_err_m, s.att_err});
  };
  StateSeries series;
  observer.on_robot_state = [&](const msg::RobotState& m) { series.robot(m); };
  observer.on_target_state = [&](const msg::TargetState& m) { series.target(m); };
  observer.applyEventsFromLog(log);
  if (!observer.measureStatesFromLog(log)) throw std::runtime_error(observer.observations().log_error);
  d.obs = observer.observations();
  mission::addMeasuredKeys(d.obs, *d.scenario, d.measured);
  readEventsAndPlans(log, d);
  series.into(d);
  if (d.base_rate.empty() && d.target_rate.empty())
    throw std::runtime_error(fmt::format("log {}: holds no robot or target state of the plant: nothing to report",
                                         log_path));
  modelImpact(d);
  d.state_digest_of_log = mission_log::stateDigestOfLog(log);
  judgeOutcome(log, d);
  const std::string plant_digest = d.launcher_summary.is_object() ? d.launcher_summary.value("state_digest", "") : "";
  if (!plant_digest.empty() && plant_digest != d.state_digest_of_log)
    d.notes.push_back(fmt::format("the logged states give the digest {}, the plant reported {}: the log does not hold "
                                  "every state the plant published, or not as published",
                                  d.state_digest_of_log, plant_digest));
  return d;
}

}  // namespace grapple::analyze

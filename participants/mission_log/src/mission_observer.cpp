#include "grapple/mission_log/mission_observer.hpp"

#include <stdexcept>

#include "grapple/bus/topics.hpp"
#include "grapple/monitor/json.hpp"
#include "grapple/participant/mission_convert.hpp"

namespace grapple::mission_log {

bool MissionObserver::apply(const msg::CapturePlan& cp) { return measures_.apply(participant::capturePlanFromMsg(cp)); }
bool MissionObserver::apply(const msg::ContactEvent& ce) { return measures_.apply(participant::contactFromMsg(ce)); }
bool MissionObserver::apply(const msg::CaptureEvent& cap) {
  if (measures_.observations().capture_time_s) return false;
  return measures_.apply(participant::captureFromMsg(*sc_.robot.model, sc_.robot.endEffector(), cap));
}
bool MissionObserver::apply(const msg::DetumblePlan& dp) {
  try {
    return measures_.apply(participant::detumblePlanFromMsg(dp));
  } catch (const std::invalid_argument&) {
    return false;  // not a usable plan (the controller aborts on it and says why)
  }
}
bool MissionObserver::apply(const msg::MissionStatus& st) { return measures_.apply(participant::statusFromMsg(st)); }

namespace {
template <class T>
T parsed(const SampleRow& row) {
  T m;
  const std::string topic(row.topic);
  monitor::fromJson(monitor::Json::parse(row.payload), m, topic);
  return m;
}
}  // namespace

void MissionObserver::applyEventsFromLog(const LogFile& log) {
  // As the launcher takes them off the bus: plans and events before the states, each topic in
  // its writer's order (the log's order is the logger's receive order).
  const std::vector<std::string_view> topics = {bus::kCapturePlan.name, bus::kContactEvent.name,
                                                bus::kCaptureEvent.name, bus::kDetumblePlan.name,
                                                bus::kMissionStatus.name};
  log.forEachSample(topics, [&](const SampleRow& row) {
    if (row.topic == bus::kCapturePlan.name) apply(parsed<msg::CapturePlan>(row));
    else if (row.topic == bus::kContactEvent.name) apply(parsed<msg::ContactEvent>(row));
    else if (row.topic == bus::kCaptureEvent.name) apply(parsed<msg::CaptureEvent>(row));
    else if (row.topic == bus::kDetumblePlan.name) apply(parsed<msg::DetumblePlan>(row));
    else apply(parsed<msg::MissionStatus>(row));
  });
}

std::vector<std::string> MissionObserver::completeFromLog(const LogFile& log) {
  // The capture event and the detumble plan are more than keys: the tracking error is judged
  // against their grasp and path. One the bus did not bring is applied from the log whole (a
  // summary once claimed a tracking error of 0 for want of the plan).
  std::vector<std::string> filled;
  const bool had_capture = measures_.observations().capture_time_s.has_value();
  const bool had_plan = measures_.observations().detumble_start_s.has_value();
  std::vector<std::string_view> whole;
  if (!measures_.hasGrasp()) whole.push_back(bus::kCaptureEvent.name);
  if (!measures_.hasPath()) whole.push_back(bus::kDetumblePlan.name);
  if (!whole.empty()) {
    log.forEachSample(whole, [&](const SampleRow& row) {
      if (row.topic == bus::kCaptureEvent.name) apply(parsed<msg::CaptureEvent>(row));
      else apply(parsed<msg::DetumblePlan>(row));
    });
  }
  if (!had_capture && measures_.observations().capture_time_s) filled.emplace_back("capture_time_s");
  if (!had_plan && measures_.observations().detumble_start_s) {
    filled.emplace_back("detumble_T_s");
    filled.emplace_back("detumble_start_s");
  }
  MissionObserver from_log(sc_);
  from_log.applyEventsFromLog(log);
  const Observations& l = from_log.observations();
  Observations& mine_all = measures_.observations();
  const auto fill = [&](std::optional<double>& mine, const std::optional<double>& theirs, const char* key) {
    if (mine || !theirs) return;
    mine = theirs;
    filled.emplace_back(key);
  };
  fill(mine_all.capture_time_s, l.capture_time_s, "capture_time_s");
  fill(mine_all.predicted_iem_kg, l.predicted_iem_kg, "predicted_iem_kg");
  fill(mine_all.predicted_fmax_n, l.predicted_fmax_n, "predicted_fmax_n");
  fill(mine_all.measured_fmax_n, l.measured_fmax_n, "measured_fmax_n");
  fill(mine_all.contact_duration_s, l.contact_duration_s, "contact_duration_s");
  fill(mine_all.contact_onset_velocity_m_s, l.contact_onset_velocity_m_s, "contact_onset_velocity_m_s");
  fill(mine_all.predicted_contact_velocity_m_s, l.predicted_contact_velocity_m_s, "predicted_contact_velocity_m_s");
  fill(mine_all.contact_time_s, l.contact_time_s, "contact_time_s");
  fill(mine_all.predicted_contact_time_s, l.predicted_contact_time_s, "predicted_contact_time_s");
  fill(mine_all.detumble_T_s, l.detumble_T_s, "detumble_T_s");
  fill(mine_all.detumble_start_s, l.detumble_start_s, "detumble_start_s");
  fill(mine_all.stabilized_time_s, l.stabilized_time_s, "stabilized_time_s");
  return filled;
}

bool MissionObserver::measureStatesFromLog(const std::string& path) {
  try {
    const LogFile log(path);
    return measureStatesFromLog(log);
  } catch (const std::exception& e) {
    measures_.setStatesError(e.what());
    return false;
  }
}

void MissionObserver::beginStates() {
  measures_.resetStates();
  measures_.on_tracking = on_tracking;
}

void MissionObserver::applyState(const msg::RobotState& rs) {
  measures_.apply(participant::robotSampleFromMsg(*sc_.robot.model, rs));
  if (on_robot_state) on_robot_state(rs);
}

void MissionObserver::applyState(const msg::TargetState& ts) {
  measures_.apply(participant::targetSampleFromMsg(ts));
  if (on_target_state) on_target_state(ts);
}

bool MissionObserver::measureStatesFromLog(const LogFile& log) {
  beginStates();
  try {
    // Per writer in order; the plant re-sends step 0 until a command arrives: judge it once.
    std::optional<std::uint64_t> robot_step, target_step;
    msg::RobotState rs;
    msg::TargetState ts;
    const std::string robot_topic(bus::kRobotState.name), target_topic(bus::kTargetState.name);
    log.forEachSample({bus::kRobotState.name, bus::kTargetState.name}, [&](const SampleRow& row) {
      if (row.writer_id != "plant") return;
      const monitor::Json j = monitor::Json::parse(row.payload);
      if (row.topic == bus::kRobotState.name) {
        monitor::fromJson(j, rs, robot_topic);
        if (robot_step && rs.header.step <= *robot_step) return;
        robot_step = rs.header.step;
        applyState(rs);
      } else {
        monitor::fromJson(j, ts, target_topic);
        if (target_step && ts.header.step <= *target_step) return;
        target_step = ts.header.step;
        applyState(ts);
      }
    });
  } catch (const std::exception& e) {
    measures_.setStatesError(e.what());
    return false;
  }
  endStates();
  return true;
}

}  // namespace grapple::mission_log

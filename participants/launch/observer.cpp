#include "observer.hpp"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "grapple/mission_log/log_file.hpp"

#include <chrono>

namespace grapple::launch {

Observer::Observer(const scenario::Scenario& scenario, const bus::ParticipantOptions& options)
    : mission_(scenario) {
  participant_ = bus::Participant::open(options);
  contact_r_ = participant_->createReader(bus::kContactEvent);
  capture_r_ = participant_->createReader(bus::kCaptureEvent);
  capture_plan_r_ = participant_->createReader(bus::kCapturePlan);
  detumble_plan_r_ = participant_->createReader(bus::kDetumblePlan);
  status_r_ = participant_->createReader(bus::kMissionStatus);
}

bool Observer::measureFromLog(const std::string& path) {
  try {
    const mission_log::LogFile log(path);
    filled_from_log_ = mission_.completeFromLog(log);
    return mission_.measureStatesFromLog(log);
  } catch (const std::exception&) {
    return mission_.measureStatesFromLog(path);  // sets log_error from the same failure
  }
}

std::string Observer::liveRun(std::chrono::milliseconds settle) {
  const auto deadline = std::chrono::steady_clock::now() + settle;
  bool seen = false;
  while (!seen && std::chrono::steady_clock::now() < deadline) {  // discovery, in 10 ms slices
    seen = status_r_->waitForMatch(1, std::chrono::milliseconds(10)) || contact_r_->matchedWriters() > 0;
  }
  if (!seen) return "";
  const std::string run = participant_->options().run_id;
  std::set<std::string> who;
  for (const bus::TopicInfo& t : participant_->discoverTopics(std::chrono::milliseconds(100))) {
    for (const bus::EndpointInfo& e : t.endpoints) {
      if (!e.is_writer || std::find(e.qos.partitions.begin(), e.qos.partitions.end(), run) == e.qos.partitions.end())
        continue;
      who.insert(fmt::format("{} ({}, participant {})", e.participant_name.empty() ? "?" : e.participant_name, e.vendor,
                             e.participant_guid));
    }
  }
  std::string list;
  for (const std::string& w : who) list += (list.empty() ? "" : ", ") + w;
  return list.empty() ? std::string("a controller or plant (discovery named no writer)") : list;
}

bool Observer::poll() {
  bool changed = false;
  const auto now = std::chrono::nanoseconds(0);
  // Events and plans first: the states after them are judged against them.
  msg::CapturePlan cp;
  while (capture_plan_r_->take(cp, now)) changed |= mission_.apply(cp);
  msg::ContactEvent ce;
  while (contact_r_->take(ce, now)) changed |= mission_.apply(ce);
  msg::CaptureEvent cap;
  while (capture_r_->take(cap, now)) changed |= mission_.apply(cap);
  msg::DetumblePlan dp;
  while (detumble_plan_r_->take(dp, now)) changed |= mission_.apply(dp);
  msg::MissionStatus st;
  while (status_r_->take(st, now)) changed |= mission_.apply(st);
  return changed;
}

}  // namespace grapple::launch

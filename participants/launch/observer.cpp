#include "observer.hpp"

#include <algorithm>
#include <set>
#include <thread>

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
  heartbeat_r_ = participant_->createReader(bus::kHeartbeat);
}

bool Observer::measureFromLog(const std::string& path, std::optional<unsigned long long> plant_steps) {
  try {
    const mission_log::LogFile log(path);
    // Only this run's log: a file left by an earlier run (its logger refused to overwrite it
    // and exited) must not lend this run its figures.
    const std::string& run = participant_->options().run_id;
    if (log.run().run_id != run) {
      mission_.failStates(fmt::format("'{}' is the log of run '{}', not of this run '{}'", path, log.run().run_id, run));
      return false;
    }
    filled_from_log_ = mission_.completeFromLog(log);
    log_gaps_ = log.stepGaps(bus::kRobotState.name, plant_steps);
    return mission_.measureStatesFromLog(log);
  } catch (const std::exception& e) {
    mission_.failStates(e.what());
    return false;
  }
}

std::vector<bus::Announcement> Observer::runAnnouncements() {
  std::vector<bus::Announcement> out;
  for (const bus::ParticipantInfo& p : participant_->discoverParticipants(std::chrono::milliseconds(0)))
    if (p.announcement && p.announcement->run_id == participant_->options().run_id) out.push_back(*p.announcement);
  return out;
}

namespace {
bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}
std::string describe(const bus::Announcement& a) {
  return fmt::format("{} ({}, host {}, pid {})", a.name, a.vendor, a.host, a.pid);
}
}  // namespace

std::string Observer::liveRun(std::chrono::milliseconds settle, const std::vector<std::string>& here) {
  const auto deadline = std::chrono::steady_clock::now() + settle;
  const bool steps_here = contains(here, "plant") || contains(here, "controller");
  bool writer_seen = false;
  std::set<std::string> who;
  // The clashes among the announcements discovery holds now.
  const auto judgeAnnouncements = [&] {
    for (const bus::Announcement& a : runAnnouncements()) {
      if (contains(here, a.name)) who.insert(describe(a));
      if (a.name == "launch") {
        std::string overlap;
        for (const std::string& s : a.starts)
          if (contains(here, s)) overlap += (overlap.empty() ? "" : "+") + s;
        if (!overlap.empty()) who.insert(fmt::format("the launcher of {} (host {}, pid {})", overlap, a.host, a.pid));
      }
    }
  };
  bool settled = false;  // once a clash is seen, 100 ms more so the message names all of them
  while (who.empty() ? !writer_seen && std::chrono::steady_clock::now() < deadline : !settled) {  // 10 ms slices
    if (!who.empty()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      settled = true;
    }
    judgeAnnouncements();
    if (who.empty() && steps_here)
      writer_seen = status_r_->waitForMatch(1, std::chrono::milliseconds(10)) || contact_r_->matchedWriters() > 0;
    else if (who.empty())
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (who.empty() && writer_seen) {
    const std::string run = participant_->options().run_id;
    const std::vector<bus::TopicInfo> topics = participant_->discoverTopics(std::chrono::milliseconds(100));
    // The writer's owner was discovered (with its announcement) after the last look above and
    // before its writer matched (seen under load: SPDP and SEDP within the 10 ms wait): judged
    // by its name now, as every announced participant is.
    judgeAnnouncements();
    for (const bus::TopicInfo& t : topics) {
      for (const bus::EndpointInfo& e : t.endpoints) {
        // Announced participants are judged by their names (a launcher on another host runs
        // the controller of this very run); here only the ones that do not announce.
        if (!e.is_writer || !contains(e.qos.partitions, run) || !e.participant_host.empty()) continue;
        if (e.topic != bus::kMissionStatus.name && e.topic != bus::kContactEvent.name) continue;
        who.insert(fmt::format("{} ({}, participant {})", e.participant_name.empty() ? "?" : e.participant_name,
                               e.vendor, e.participant_guid));
      }
    }
  }
  std::string list;
  for (const std::string& w : who) list += (list.empty() ? "" : ", ") + w;
  return list;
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
  if (clock_r_) {
    while (clock_r_->take(clock_sample_, now)) {
      const msg::Header& h = clock_sample_.header;
      if (clock_.seen && h.step < clock_.step) continue;  // a re-send
      clock_ = {.seen = true, .t_s = h.sim_time_s, .step = h.step};
    }
  }
  while (heartbeat_r_->take(beat_sample_, now)) {
    Beat& b = beats_[beat_sample_.name];
    b.last = beat_sample_;
    b.at = std::chrono::steady_clock::now();
  }
  return changed;
}

}  // namespace grapple::launch

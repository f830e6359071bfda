#include "observer.hpp"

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

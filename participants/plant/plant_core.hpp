// The plant's side of the lockstep step protocol without a bus (docs/plant.md): the step sample
// of step k (stamped, in the state digest), a command applied or refused, one control period
// stepped and what happened in it (contact events, the trace of a finished episode, the capture
// event, SAFE). grapple-plant's loop (plant_node.hpp) writes these samples to the bus and waits
// for the commands; grapple-analyze mission hands them to the other participants' cores in one
// process. Both run this code, so both give the same states and the same digest.
#pragma once

#include <spdlog/logger.h>

#include <cstdint>
#include <memory>
#include <string>

#include "grapple/bus/messages.hpp"
#include "grapple/mission_log/state_digest.hpp"
#include "grapple/plant/plant.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::plant_node {

// Robot/target state messages from the plant's measurements (header filled by the caller).
void fillRobotState(plant::Plant& p, msg::RobotState& out);
void fillTargetState(plant::Plant& p, msg::TargetState& out);
void fillContactEvent(const plant::ContactEpisode& e, const plant::ContactSample& c, bool in_contact,
                      msg::ContactEvent& out);
// The trace message of a finished episode (header filled by the caller). `t` is the plant's
// trace of it, or nullptr when its slot was reused (then: no samples, truncated).
void fillContactTrace(const plant::ContactEpisode& e, const plant::ContactTrace* t, msg::ContactTrace& out);
void fillCaptureEvent(const plant::CaptureRecord& c, const plant::Plant& p, msg::CaptureEvent& out);

// Converts a command to an actuation. Returns "" if it can be applied, else the reason (unknown
// mode, wrong joint count, NaN/Inf naming the field and index). kZero and kSafe give zero torques.
std::string toActuation(const msg::ActuatorCommand& cmd, int nj, plant::Actuation& out);

// Where the core's event samples go, each stamped: the bus writers, or the in-process run.
class Outputs {
 public:
  virtual ~Outputs() = default;
  virtual void contact(const msg::ContactEvent& e) = 0;  // touch, periodic while in contact, final
  virtual void trace(const msg::ContactTrace& t) = 0;    // once per finished episode
  virtual void capture(const msg::CaptureEvent& e) = 0;  // once, at the latch
  virtual void status(const msg::MissionStatus& s) = 0;  // SAFE, once
};

// The headers of each topic's samples (HeaderStamper): a bus writer's own, or the in-process run's.
struct Stampers {
  msg::HeaderStamper* clock = nullptr;
  msg::HeaderStamper* robot = nullptr;
  msg::HeaderStamper* target = nullptr;
  msg::HeaderStamper* step = nullptr;
  msg::HeaderStamper* contact = nullptr;
  msg::HeaderStamper* trace = nullptr;
  msg::HeaderStamper* capture = nullptr;
  msg::HeaderStamper* status = nullptr;
};

class Core {
 public:
  // realtime > 0: the clock sample says real time at that factor; 0: lockstep. end_time_s: the
  // run's end (sim.end_time_s or --end-time). `log`: where the plant's lines go (touch, latch,
  // SAFE, rejected commands, joint limits). Throws scenario/plant errors.
  Core(const scenario::Scenario& sc, double end_time_s, double realtime, Stampers stampers, Outputs& out,
       std::shared_ptr<spdlog::logger> log);

  // The step sample of step k (robot, target and clock stamped by their own topics' stampers),
  // added to the digest. The same sample is what a re-send of step 0 writes again.
  const msg::StepState& state(std::uint64_t k, double wall_time_s);
  const msg::StepState& lastState() const { return step_sample_; }
  // After state(k): why the run ends at this step ("controller": a kEnd command was applied;
  // "end_time": the end time is reached), or "" when it goes on.
  std::string endsHere() const;
  // The command for step k: applied, or refused when invalid (counted, logged, the previous one
  // held; returns false). kSafe enters SAFE; in SAFE nothing but zero actuation is applied.
  bool apply(const msg::ActuatorCommand& c, std::uint64_t k);
  // Zero actuation for the rest of the run; the status sample says why (once).
  void enterSafe(std::uint64_t k, const std::string& reason);
  // Steps one control period from step k and hands what happened to the outputs (stamped with
  // step k + 1). On a numerical fault: SAFE, then std::runtime_error naming it.
  void advance(std::uint64_t k);

  plant::Plant& plant() { return plant_; }
  double period_s() const { return period_; }
  bool safe() const { return safe_; }
  std::uint64_t rejectedCommands() const { return rejected_; }
  std::string digest() const { return digest_.hex(); }

 private:
  void publishEvents(std::uint64_t k);
  void publishCapture(std::uint64_t k);
  void reportJointLimits();

  std::shared_ptr<spdlog::logger> log_;
  plant::Plant plant_;
  const int nj_;
  const double period_;
  const double end_time_;
  Stampers st_;
  Outputs& out_;
  mission_log::StateDigest digest_;  // state_digest (mission_log/state_digest.hpp)
  // One sample per step for the mission's participants (grapple/step_state); its parts are the
  // samples of the three contract topics.
  msg::StepState step_sample_;
  msg::ContactTrace trace_;
  plant::Actuation act_;
  bool safe_ = false;
  bool end_requested_ = false;      // a kEnd command was applied
  std::size_t episodes_seen_ = 0;   // episodes whose touch event was published
  std::size_t episodes_closed_ = 0;
  bool capture_sent_ = false;
  std::uint64_t limit_hits_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace grapple::plant_node

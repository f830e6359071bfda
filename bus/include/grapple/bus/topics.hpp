// The fixed topic names of mission.md, each bound to its message type and QoS profile.
// A `--run-id` selects a DDS partition, so the names never change between runs.
#pragma once

#include <string_view>

#include "grapple/bus/messages.hpp"

namespace grapple::bus {

// QoS profiles (set explicitly on every entity, both vendors; see bus.hpp for the contract).
enum class QosProfile {
  kState,    // reliable, volatile, keep-all: lockstep needs every step (states, clock)
  kCommand,  // reliable, volatile, keep-all: every command answers one step
  kPlan,     // reliable, transient-local, keep-last 1: late joiners get the latest plan
  kEvent,    // reliable, transient-local, keep-last 256: contact/capture/status history
  kTrace,    // reliable, transient-local, keep-last 16: contact traces (large: up to 20,000 sub-steps)
  kHeartbeat,  // reliable, volatile, keep-last 32: signs of life, a writer never blocks on them
};

template <class T>
struct Topic {
  using Message = T;
  std::string_view name;
  QosProfile qos;
};

inline constexpr Topic<msg::Clock> kClock{"grapple/clock", QosProfile::kState};
inline constexpr Topic<msg::RobotState> kRobotState{"grapple/robot_state", QosProfile::kState};
inline constexpr Topic<msg::TargetState> kTargetState{"grapple/target_state", QosProfile::kState};
// The three above in one sample per step (what the mission's own participants read).
inline constexpr Topic<msg::StepState> kStepState{"grapple/step_state", QosProfile::kState};
// Step 0's step_state once more, transient-local (kPlan: keep-last 1): the mission's initial
// conditions outlive the moment they were published, so a capture planner that joins late (a
// restart) plans from them as the first one did (lockstep: the plan answers step 0).
inline constexpr Topic<msg::StepState> kInitialState{"grapple/initial_state", QosProfile::kPlan};
inline constexpr Topic<msg::ActuatorCommand> kActuatorCommand{"grapple/actuator_command",
                                                              QosProfile::kCommand};
inline constexpr Topic<msg::ContactEvent> kContactEvent{"grapple/contact_event", QosProfile::kEvent};
// One sample per contact episode, at its end (kTrace: a late joiner gets the last 16 episodes).
inline constexpr Topic<msg::ContactTrace> kContactTrace{"grapple/contact_trace", QosProfile::kTrace};
inline constexpr Topic<msg::CaptureEvent> kCaptureEvent{"grapple/capture_event", QosProfile::kEvent};
inline constexpr Topic<msg::CapturePlan> kCapturePlan{"grapple/capture_plan", QosProfile::kPlan};
inline constexpr Topic<msg::DetumblePlan> kDetumblePlan{"grapple/detumble_plan", QosProfile::kPlan};
inline constexpr Topic<msg::MissionStatus> kMissionStatus{"grapple/mission_status",
                                                          QosProfile::kEvent};
// Every participant's sign of life (participant::Heartbeat; grapple-launch names one that falls
// silent). Supervision, not mission data: the logger logs it only when asked (--topics).
inline constexpr Topic<msg::Heartbeat> kHeartbeat{"grapple/heartbeat", QosProfile::kHeartbeat};

// Calls f(topic) for every topic above, in a fixed order (monitor, logger, tests).
template <class F>
void forEachTopic(F&& f) {
  f(kClock);
  f(kRobotState);
  f(kTargetState);
  f(kStepState);
  f(kInitialState);
  f(kActuatorCommand);
  f(kContactEvent);
  f(kContactTrace);
  f(kCaptureEvent);
  f(kCapturePlan);
  f(kDetumblePlan);
  f(kMissionStatus);
  f(kHeartbeat);
}

}  // namespace grapple::bus

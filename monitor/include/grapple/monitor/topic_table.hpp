// The fixed topics of grapple/bus/topics.hpp as the monitor and the logger see them: names,
// short names, QoS profile, the message struct's name, and a dispatch from a run-time name to
// the compile-time Topic<T>.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "grapple/monitor/json.hpp"

#include "grapple/bus/topics.hpp"

namespace grapple::monitor {

class TopicError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TopicEntry {
  std::string_view name;          // "grapple/robot_state"
  std::string_view short_name;    // "robot_state"
  std::string_view message_type;  // "grapple::msg::RobotState"
  bus::QosProfile qos;
};

// Every topic, in forEachTopic order.
const std::vector<TopicEntry>& topicTable();

// Accepts "grapple/robot_state", "/grapple/robot_state" and "robot_state". Throws TopicError
// "unknown topic 'x' (valid: grapple/clock, ...)" in one line.
const TopicEntry& resolveTopic(std::string_view name);

// The valid full names, comma separated ("grapple/clock, grapple/robot_state, ...").
std::string validTopicNames();

// "state" / "command" / "plan" / "event", and what the profile means on the wire.
std::string_view qosProfileName(bus::QosProfile q);
std::string qosProfileDescription(bus::QosProfile q);

// The JSON of a default-constructed sample of the topic's type (for --field validation).
Json defaultSampleJson(const TopicEntry& topic);

// Calls f(topic) with the Topic<T> constant whose name equals entry.name; returns f's result.
template <class F>
decltype(auto) visitTopic(const TopicEntry& entry, F&& f) {
  using bus::kActuatorCommand, bus::kCaptureEvent, bus::kCapturePlan, bus::kClock,
      bus::kContactEvent, bus::kContactTrace, bus::kDetumblePlan, bus::kMissionStatus, bus::kRobotState,
      bus::kStepState, bus::kTargetState, bus::kInitialState, bus::kHeartbeat;
  const std::string_view n = entry.name;
  if (n == kClock.name) return f(kClock);
  if (n == kRobotState.name) return f(kRobotState);
  if (n == kTargetState.name) return f(kTargetState);
  if (n == kStepState.name) return f(kStepState);
  if (n == kInitialState.name) return f(kInitialState);
  if (n == kActuatorCommand.name) return f(kActuatorCommand);
  if (n == kContactEvent.name) return f(kContactEvent);
  if (n == kContactTrace.name) return f(kContactTrace);
  if (n == kCaptureEvent.name) return f(kCaptureEvent);
  if (n == kCapturePlan.name) return f(kCapturePlan);
  if (n == kDetumblePlan.name) return f(kDetumblePlan);
  if (n == kMissionStatus.name) return f(kMissionStatus);
  if (n == kHeartbeat.name) return f(kHeartbeat);
  throw TopicError("topic '" + std::string(n) + "' has no type binding");
}

}  // namespace grapple::monitor

#include "grapple/monitor/topic_table.hpp"

#include "grapple/monitor/json.hpp"

namespace grapple::monitor {
namespace {

constexpr std::string_view typeName(const msg::Clock*) { return "grapple::msg::Clock"; }
constexpr std::string_view typeName(const msg::RobotState*) { return "grapple::msg::RobotState"; }
constexpr std::string_view typeName(const msg::TargetState*) {
  return "grapple::msg::TargetState";
}
constexpr std::string_view typeName(const msg::StepState*) { return "grapple::msg::StepState"; }
constexpr std::string_view typeName(const msg::ActuatorCommand*) {
  return "grapple::msg::ActuatorCommand";
}
constexpr std::string_view typeName(const msg::ContactEvent*) {
  return "grapple::msg::ContactEvent";
}
constexpr std::string_view typeName(const msg::ContactTrace*) {
  return "grapple::msg::ContactTrace";
}
constexpr std::string_view typeName(const msg::CaptureEvent*) {
  return "grapple::msg::CaptureEvent";
}
constexpr std::string_view typeName(const msg::CapturePlan*) {
  return "grapple::msg::CapturePlan";
}
constexpr std::string_view typeName(const msg::DetumblePlan*) {
  return "grapple::msg::DetumblePlan";
}
constexpr std::string_view typeName(const msg::MissionStatus*) {
  return "grapple::msg::MissionStatus";
}
constexpr std::string_view typeName(const msg::Heartbeat*) { return "grapple::msg::Heartbeat"; }

std::vector<TopicEntry> buildTable() {
  std::vector<TopicEntry> t;
  bus::forEachTopic([&t](const auto& topic) {
    using T = typename std::decay_t<decltype(topic)>::Message;
    std::string_view shortName = topic.name;
    if (const auto slash = shortName.rfind('/'); slash != std::string_view::npos) {
      shortName.remove_prefix(slash + 1);
    }
    t.push_back({topic.name, shortName, typeName(static_cast<const T*>(nullptr)), topic.qos});
  });
  return t;
}

}  // namespace

const std::vector<TopicEntry>& topicTable() {
  static const std::vector<TopicEntry> table = buildTable();
  return table;
}

std::string validTopicNames() {
  std::string names;
  for (const TopicEntry& e : topicTable()) {
    names += names.empty() ? "" : ", ";
    names += e.name;
  }
  return names;
}

const TopicEntry& resolveTopic(std::string_view name) {
  std::string_view n = name;
  if (!n.empty() && n.front() == '/') n.remove_prefix(1);  // ros2 habit: "/grapple/clock"
  for (const TopicEntry& e : topicTable()) {
    if (n == e.name || n == e.short_name) return e;
  }
  throw TopicError("unknown topic '" + std::string(name) + "' (valid: " + validTopicNames() +
                   "; the prefix grapple/ may be left out)");
}

std::string_view qosProfileName(bus::QosProfile q) {
  switch (q) {
    case bus::QosProfile::kState: return "state";
    case bus::QosProfile::kCommand: return "command";
    case bus::QosProfile::kPlan: return "plan";
    case bus::QosProfile::kEvent: return "event";
    case bus::QosProfile::kTrace: return "trace";
    case bus::QosProfile::kHeartbeat: return "heartbeat";
  }
  return "unknown";
}

std::string qosProfileDescription(bus::QosProfile q) {
  switch (q) {
    case bus::QosProfile::kState:
    case bus::QosProfile::kCommand: return "reliable, volatile, keep-all";
    case bus::QosProfile::kPlan: return "reliable, transient-local, keep-last 1";
    case bus::QosProfile::kEvent: return "reliable, transient-local, keep-last 256";
    case bus::QosProfile::kTrace: return "reliable, transient-local, keep-last 16";
    case bus::QosProfile::kHeartbeat: return "reliable, volatile, keep-last 32";
  }
  return "unknown";
}

Json defaultSampleJson(const TopicEntry& topic) {
  return visitTopic(topic, [](const auto& t) {
    using T = typename std::decay_t<decltype(t)>::Message;
    return toJson(T{});
  });
}

}  // namespace grapple::monitor

// Message <-> JSON for every type of grapple/bus/messages.hpp. Used by grapple-monitor (echo)
// and meant for the logger (SQLite rows) and its replay (fromJson).
//
// Mapping: every struct field becomes a key of the same name; Vec3/Quat and vectors become
// arrays (quaternions scalar first, as in the struct); enums become upper-case names
// ("APPROACH", "TORQUE", "LOCKSTEP", "POSE"); bool stays bool; integers stay integers (uint64
// exact). A non-finite double stays a NaN/inf inside the json value, which json::dump() writes
// as null; fromJson reads null as NaN (so inf loses its sign through text JSON).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "grapple/bus/messages.hpp"

namespace grapple::monitor {

// Keys keep the struct's field order (header first), as `ros2 topic echo` shows them.
using Json = nlohmann::ordered_json;

// Bad input to fromJson / an enum name parser: the message names the key path and the value.
class IntrospectError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Enum names, both ways. The parsers throw IntrospectError listing the valid names.
std::string_view toName(msg::ClockMode v);
std::string_view toName(msg::CommandMode v);
std::string_view toName(msg::TaskMode v);
std::string_view toName(msg::Phase v);
msg::ClockMode parseClockMode(std::string_view name);
msg::CommandMode parseCommandMode(std::string_view name);
msg::TaskMode parseTaskMode(std::string_view name);
msg::Phase parsePhase(std::string_view name);

// The top-level field names of a message struct ("grapple::msg::RobotState": header,
// base_pose_I, ...), in declaration order, from its one field list (grapple/bus/fields.hpp).
// Throws IntrospectError for an unknown type name.
std::vector<std::string_view> fieldNames(std::string_view message_type);

// Struct -> json object. [allocates]
Json toJson(const msg::Header& v);
Json toJson(const msg::Pose& v);
Json toJson(const msg::Twist& v);
Json toJson(const msg::Clock& v);
Json toJson(const msg::RobotState& v);
Json toJson(const msg::TargetState& v);
Json toJson(const msg::StepState& v);
Json toJson(const msg::ActuatorCommand& v);
Json toJson(const msg::ContactEvent& v);
Json toJson(const msg::ContactTrace& v);
Json toJson(const msg::CaptureEvent& v);
Json toJson(const msg::CapturePlan& v);
Json toJson(const msg::DetumblePlan& v);
Json toJson(const msg::MissionStatus& v);
Json toJson(const msg::Heartbeat& v);

// json object -> struct, strict: a missing key, an extra key, a wrong type, a wrong array
// length or an unknown enum name throws IntrospectError naming the key path (e.g.
// "robot_state.base_pose_I.orientation: expected an array of 4 numbers, got [1,0]").
// `path` prefixes the key paths in messages (the logger passes the topic name).
void fromJson(const Json& j, msg::Header& out, std::string_view path = "");
void fromJson(const Json& j, msg::Pose& out, std::string_view path = "");
void fromJson(const Json& j, msg::Twist& out, std::string_view path = "");
void fromJson(const Json& j, msg::Clock& out, std::string_view path = "");
void fromJson(const Json& j, msg::RobotState& out, std::string_view path = "");
void fromJson(const Json& j, msg::TargetState& out, std::string_view path = "");
void fromJson(const Json& j, msg::StepState& out, std::string_view path = "");
void fromJson(const Json& j, msg::ActuatorCommand& out, std::string_view path = "");
void fromJson(const Json& j, msg::ContactEvent& out, std::string_view path = "");
void fromJson(const Json& j, msg::ContactTrace& out, std::string_view path = "");
void fromJson(const Json& j, msg::CaptureEvent& out, std::string_view path = "");
void fromJson(const Json& j, msg::CapturePlan& out, std::string_view path = "");
void fromJson(const Json& j, msg::DetumblePlan& out, std::string_view path = "");
void fromJson(const Json& j, msg::MissionStatus& out, std::string_view path = "");
void fromJson(const Json& j, msg::Heartbeat& out, std::string_view path = "");

// Convenience: T from json, same errors as fromJson.
template <class T>
T fromJsonAs(const Json& j, std::string_view path = "") {
  T out{};
  fromJson(j, out, path);
  return out;
}

}  // namespace grapple::monitor

// Bus messages <-> the mission library's inputs and answer (grapple/mission/inputs.hpp): the one
// place the controller, the launcher and the log reader convert them. Validating a message
// (sizes, NaN: the controller's checks) comes first; these convert what is well-formed and
// throw std::invalid_argument naming the writer where a size does not match the model.
#pragma once

#include "grapple/bus/messages.hpp"
#include "grapple/mission/inputs.hpp"
#include "grapple/mission/measures.hpp"
#include "grapple/model/model.hpp"

namespace grapple::participant {

mission::RobotSample robotSampleFromMsg(const model::Model& model, const msg::RobotState& m);
mission::TargetSample targetSampleFromMsg(const msg::TargetState& m);
mission::CapturePlan capturePlanFromMsg(const msg::CapturePlan& m);
mission::ContactEvent contactFromMsg(const msg::ContactEvent& m);
// The grasp measured from the event's robot and target (graspFromMsg).
mission::CaptureEvent captureFromMsg(const model::Model& model, const model::PointRef& ee, const msg::CaptureEvent& m);
// A rejected plan keeps only its ids and reason; else the path (pathFromMsg: throws on a bad
// degree or point count).
mission::DetumblePlan detumblePlanFromMsg(const msg::DetumblePlan& m);
// Who wrote a status: the controller, the plant, or another writer (by writer id prefix).
mission::StatusReport statusFromMsg(const msg::MissionStatus& m);

// The command for the plant: header step and time from the answer (writer id and seq are the
// writer's), the torques from u = [base force; base torque; joints].
void commandToMsg(const mission::Command& c, msg::ActuatorCommand& out);

}  // namespace grapple::participant

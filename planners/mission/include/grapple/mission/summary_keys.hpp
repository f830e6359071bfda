// The mission summary's measured keys (mission.md "Mission summary JSON"), written from
// Observations in one place: grapple-launch's summary, grapple-analyze report and the
// controller's own summary line all use these names.
#pragma once

#include <nlohmann/json.hpp>

#include "grapple/mission/measures.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::mission {

// capture_time_s ... detumble_time_s and the state measurements (max_abs_ee_torque_nm ...
// states_measured), in the summary's order; null where the run or the log has no value. The
// scenario gives the limits shown beside them (max_contact_force_n).
void addMeasuredKeys(const Observations& ob, const scenario::Scenario& sc, nlohmann::ordered_json& j);

// How the tools print a mission summary (grapple-launch, grapple-analyze mission): one JSON
// object on a line with `json`, else a "key value" line per key (strings bare). Flushes stdout.
void printSummary(const nlohmann::ordered_json& j, bool json);

}  // namespace grapple::mission

// The mission summary's measured keys (mission.md "Mission summary JSON"), written from
// Observations in one place: grapple-launch's summary, grapple-analyze report and the
// controller's own summary line all use these names.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <utility>

#include "grapple/mission/measures.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::mission {

// capture_time_s ... detumble_time_s and the state measurements (max_abs_ee_torque_nm ...
// states_measured), in the summary's order; null where the run or the log has no value. The
// scenario gives the limits shown beside them (max_contact_force_n).
void addMeasuredKeys(const Observations& ob, const scenario::Scenario& sc, nlohmann::ordered_json& j);

// The outcome of a mission as its observations tell it, with its reason: SAFE (the plant said
// so), the terminal phase reached, or TIMEOUT (the plant reached its end without one). The
// launcher puts its own failures (a participant that died, a limit) before this.
std::pair<std::string, std::string> outcomeOf(const Observations& ob);
// A mission that met its goal (exit code 0 of grapple-launch and grapple-analyze mission):
// STABILIZED, or CAPTURED when the scenario has no detumble phase.
bool succeeded(const std::string& outcome, const scenario::Scenario& sc);

// How the tools print a mission summary (grapple-launch, grapple-analyze mission): one JSON
// object on a line with `json`, else a "key value" line per key (strings bare). Flushes stdout.
void printSummary(const nlohmann::ordered_json& j, bool json);

}  // namespace grapple::mission

#pragma once
// grapple-analyze detumble: the detumble planner offline, from a scenario's capture-instant
// state or from the built-in cases of detumble.md §5.
#include <CLI/CLI.hpp>

#include "grapple/detumble/problem.hpp"
#include "grapple/scenario/scenario.hpp"

namespace grapple::analyze {

// Adds `detumble --scenario FILE | --case 20|50|heavy [--weights w1,w2] [--degree M] [--seed S]
// [--repeat N] [--json]` (also declared in commands.hpp).
void addDetumbleCommand(CLI::App& app);

// The detumble problem and PSO options of a scenario: its detumble section (limits, degree,
// weights, box, duration bracket, PSO settings), its estimate's inertia and its
// detumble.capture_state. Throws std::invalid_argument naming the file and key when the
// scenario has no capture_state. The workspace hook is left empty.
void detumbleFromScenario(const scenario::Scenario& s, detumble::DetumbleProblem* problem,
                          detumble::PsoOptions* options);

}  // namespace grapple::analyze

#pragma once
// grapple-analyze detumble: the detumble planner offline, from a scenario's capture-instant
// state or from the built-in cases of detumble.md §5.
#include <CLI/CLI.hpp>

namespace grapple::analyze {

// Adds `detumble --scenario FILE | --case 20|50|heavy [--weights w1,w2] [--degree M] [--seed S]
// [--repeat N] [--json]` (also declared in commands.hpp).
void addDetumbleCommand(CLI::App& app);
// The scenario -> problem mapping lives in grapple/detumble/from_scenario.hpp (shared with
// grapple-detumbler).

}  // namespace grapple::analyze

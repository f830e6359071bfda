// The mission's phases (mission.md "Phases"): the one enum and the one table of their names.
// Header only, no dependencies: the mission library decides the phases, the bus carries them
// (bus/messages.hpp uses this enum for MissionStatus; the IDL mirrors its values).
#pragma once

#include <cstdint>

namespace grapple::mission {

enum class Phase : std::uint8_t {
  kInit = 0, kApproach = 1, kContact = 2, kCaptured = 3, kDetumbling = 4,
  kStabilized = 5, kAborted = 6, kSafe = 7, kTimeout = 8,
};
inline constexpr Phase kPhases[] = {Phase::kInit,       Phase::kApproach,   Phase::kContact,
                                    Phase::kCaptured,   Phase::kDetumbling, Phase::kStabilized,
                                    Phase::kAborted,    Phase::kSafe,       Phase::kTimeout};

// The mission.md name of a phase ("STABILIZED", ...), "UNKNOWN" for a value out of range.
constexpr const char* phaseName(Phase p) {
  switch (p) {
    case Phase::kInit: return "INIT";
    case Phase::kApproach: return "APPROACH";
    case Phase::kContact: return "CONTACT";
    case Phase::kCaptured: return "CAPTURED";
    case Phase::kDetumbling: return "DETUMBLING";
    case Phase::kStabilized: return "STABILIZED";
    case Phase::kAborted: return "ABORTED";
    case Phase::kSafe: return "SAFE";
    case Phase::kTimeout: return "TIMEOUT";
  }
  return "UNKNOWN";
}

// A phase after which the mission is over: STABILIZED, ABORTED, SAFE, TIMEOUT, and CAPTURED when
// the scenario has no detumble phase (capture_ends_mission; mission.md "Phases").
constexpr bool isTerminal(Phase p, bool capture_ends_mission) {
  return p == Phase::kStabilized || p == Phase::kAborted || p == Phase::kSafe || p == Phase::kTimeout ||
         (p == Phase::kCaptured && capture_ends_mission);
}

}  // namespace grapple::mission

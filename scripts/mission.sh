#!/usr/bin/env bash
# Set up (packages, configure, build) and run the main job: the default 7-DOF mission
# (scenarios/wang7dof-20.yaml: approach, contact, latch, detumble, stabilize) with every
# participant on Cyclone DDS in its own process, in lockstep. Progress on stderr, the summary
# on stdout; the log (SQLite) in logs/. Extra arguments go to grapple-launch (e.g. --json,
# --dds-of plant=fastdds, --realtime 1). Exit 0 only when the mission ends STABILIZED.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/scripts/setup.sh"
bin="${GRAPPLE_BUILD_DIR:-$repo/build}/bin"
mkdir -p "$repo/logs"
run_id="mission-$(date +%Y%m%d-%H%M%S)-$$"
exec "$bin/grapple-launch" "$repo/scenarios/wang7dof-20.yaml" --dds cyclonedds --run-id "$run_id" \
  --log "$repo/logs/$run_id.sqlite" "$@"

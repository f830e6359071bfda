#!/usr/bin/env bash
# Set up (packages, configure, build) and run the main job on Cyclone DDS.
# Until the end-to-end mission exists this is the bus demo: a publisher and grapple-monitor
# on a private run id, showing a few robot_state samples and the topic list.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/scripts/setup.sh"
bin="${GRAPPLE_BUILD_DIR:-$repo/build}/bin"
run_id="mission-$$"
"$bin/grapple-bus-demo" --dds cyclonedds --run-id "$run_id" --rate 20 --duration 6 >/dev/null &
demo=$!
trap 'kill $demo 2>/dev/null || true' EXIT
"$bin/grapple-monitor" echo grapple/robot_state --dds cyclonedds --run-id "$run_id" --count 2 --timeout 10
"$bin/grapple-monitor" list --dds cyclonedds
wait $demo

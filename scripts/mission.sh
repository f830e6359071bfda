#!/usr/bin/env bash
# Set up (packages, configure, build) and run the main job: the default 7-DOF mission
# (scenarios/wang7dof-20.yaml: approach, contact, latch, detumble, stabilize) with every
# participant on Cyclone DDS in its own process, in lockstep. Progress on stderr, the summary
# on stdout; the log (SQLite) in logs/, and the mission's report (HTML page, figures as SVG and
# PNG, docs/report.md) made from that log in logs/<run id>-report/: the last line names it.
# Extra arguments go to grapple-launch (e.g. --json, --dds-of plant=fastdds, --realtime 1); with
# --json the report's line goes to stderr, so the summary stays the last line of stdout.
# Exit 0 only when the mission ends STABILIZED.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/scripts/setup.sh"
bin="${GRAPPLE_BUILD_DIR:-$repo/build}/bin"
mkdir -p "$repo/logs"
run_id="mission-$(date +%Y%m%d-%H%M%S)-$$"
log="$repo/logs/$run_id.sqlite"
rc=0
"$bin/grapple-launch" "$repo/scenarios/wang7dof-20.yaml" --dds cyclonedds --run-id "$run_id" --log "$log" "$@" || rc=$?
if [ -f "$log" ]; then
  out="$repo/logs/$run_id-report"
  json=0
  for a in "$@"; do [ "$a" = "--json" ] && json=1; done
  if "$bin/grapple-analyze" report "$log" --out "$out" > "$out.txt" 2>&1; then
    line="report: $out/report.html"
  else
    line="report: not written ($(tail -n 1 "$out.txt"))"
  fi
  rm -f "$out.txt"
  if [ "$json" = 1 ]; then echo "$line" >&2; else echo "$line"; fi
fi
exit "$rc"

#!/usr/bin/env bash
# Campaign throughput (issue 17): N dispersed wang7dof-20 missions in one process each
# (grapple-analyze mission), and M of them as whole five-process DDS missions (grapple-launch),
# on the local pool, with the wall time of each against its target (1,000 in process in under
# 15 min, goal 5; 100 full-DDS in under 10 min) and, as the baseline measured in the same run,
# one mission through grapple-launch: how many times faster a run goes in process.
#
#   bench/campaign.sh [build-dir]     (default: build; run scripts/setup.sh first)
#   RUNS=1000 DDS_RUNS=100 JOBS=2 bench/campaign.sh
# Not part of the test suite: these machines are shared and the numbers are load-dependent.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
bin="$build/bin"
runs="${RUNS:-1000}"
dds_runs="${DDS_RUNS:-100}"
jobs="${JOBS:-2}"
for b in grapple-campaign grapple-analyze grapple-launch; do
  [[ -x "$bin/$b" ]] || { echo "missing $bin/$b: run scripts/setup.sh (or build it)" >&2; exit 1; }
done
work="$(mktemp -d /tmp/grapple-bench-campaign.XXXXXX)"
trap 'rm -rf "$work"' EXIT
base="$repo/scenarios/campaigns/wang7dof-20-wide.yaml"

# The acceptance dispersions with the run count of this bench.
campaign() {  # name runs
  sed -e "s/^name: .*/name: $1/" -e "s/^runs: .*/runs: $2/" -e "s|^scenario: .*|scenario: $repo/scenarios/wang7dof-20.yaml|" \
    "$base" > "$work/$1.yaml"
  echo "$work/$1.yaml"
}
seconds() { python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$@"; }

t0=$(date +%s.%N)
"$bin/grapple-launch" "$repo/scenarios/wang7dof-20.yaml" --json --log "$work/one.sqlite" > /dev/null 2>&1
one_launch=$(seconds "$t0" "$(date +%s.%N)")
t0=$(date +%s.%N)
"$bin/grapple-analyze" mission "$repo/scenarios/wang7dof-20.yaml" --json > /dev/null 2>&1
one_inproc=$(seconds "$t0" "$(date +%s.%N)")
echo "baseline, one wang7dof-20 mission: grapple-launch ${one_launch} s, grapple-analyze mission ${one_inproc} s"

run() {  # name runs mode
  local file
  file="$(campaign "$1" "$2")"
  local t0 t1
  t0=$(date +%s.%N)
  "$bin/grapple-campaign" "$file" --jobs "$jobs" --mode "$3" --out "$work/$1" --json > "$work/$1.json" 2> "$work/$1.err" || true
  t1=$(date +%s.%N)
  local wall
  wall=$(seconds "$t0" "$t1")
  python3 - "$work/$1.json" "$wall" "$2" "$3" "$4" "$jobs" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
wall, n, mode, limit, jobs = float(sys.argv[2]), int(sys.argv[3]), sys.argv[4], float(sys.argv[5]), sys.argv[6]
done = j["runs_done"]
print(f"{mode:>10}: {done} of {n} runs in {wall:.1f} s ({wall / max(1, done):.3f} s a run, --jobs {jobs}), "
      f"{j['passed']} passed ({100 * j['success_rate']:.1f} %, Wilson {100 * j['success_rate_95'][0]:.1f}-"
      f"{100 * j['success_rate_95'][1]:.1f} %); target {limit:.0f} s: {'met' if wall < limit and done == n else 'NOT met'} "
      f"({wall / limit:.2f} of it)")
PY
}
run in-process "$runs" in-process 900
run processes "$dds_runs" processes 600
python3 - "$one_launch" "$one_inproc" <<'PY'
import sys
print(f"one run in process is {float(sys.argv[1]) / float(sys.argv[2]):.1f}x faster than through grapple-launch (same run)")
PY

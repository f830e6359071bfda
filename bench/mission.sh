#!/usr/bin/env bash
# The lockstep mission at the transport limit (issue 11): wang7dof-20 through grapple-launch on
# cyclonedds, fastdds and mixed vendors, with the bus round trip and ddsperf measured in the
# same run, as ratios. Per mission: steps per second and the real-time factor of the stepping
# loop, the per-step profile from the participants' own loop timestamps (plant and controller
# compute, publish, the rest = transport and hand-offs), and the state digest.
# Then the control-rate study: the same mission at control.rate_hz 100, 250 and 1000.
#
#   bench/mission.sh [build-dir]        (default: build; run scripts/setup.sh first)
#   RUNS=3 bench/mission.sh             (missions per vendor pairing; the median is reported)
#   STUDY=0 bench/mission.sh            (skip the control-rate study)
# Not part of the test suite: these machines are shared and the numbers are load-dependent.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
bin="$build/bin"
runs="${RUNS:-3}"
for b in grapple-launch grapple-bus-roundtrip; do
  [[ -x "$bin/$b" ]] || { echo "missing $bin/$b: run scripts/setup.sh (or build it)" >&2; exit 1; }
done
command -v ddsperf > /dev/null || { echo "missing ddsperf (apt-get install cyclonedds-tools)" >&2; exit 1; }
work="$(mktemp -d /tmp/grapple-bench-mission.XXXXXX)"
trap 'rm -rf "$work"' EXIT
domain=$((60 + $$ % 40))

# 1. Transport anchors, same run: our state round trip (Cyclone, both ends on the wait-set) and
# ddsperf's (it prints half the round trip; x2 here, see bench/bus/run_roundtrip.sh), each
# measured three times, interleaved, and the median taken: on 2 shared cores one measurement
# moves by 30 % with where the two ends happen to run. ddsperf also with both ends on one CPU
# (taskset), the placement grapple-launch gives the plant and the controller (--cpus auto): the
# mission's transport is compared with the lower of the two.
ddsperf_rt() {  # [taskset prefix...]: one ddsperf round trip median [us]
  local d=$((domain + 1))
  "$@" ddsperf -i "$d" -D 8 pong waitset > /dev/null 2>&1 &
  local pong=$!
  sleep 0.5
  "$@" ddsperf -i "$d" -D 6 ping waitset > "$work/ddsperf.log" 2>&1 || true
  kill "$pong" 2>/dev/null || true; wait "$pong" 2>/dev/null || true
  local half
  half="$(grep -E ' 50% ' "$work/ddsperf.log" | tail -n 2 | head -n 1 | sed -nE 's/.* 50% ([0-9.]+)us.*/\1/p')"
  awk -v h="$half" 'BEGIN { printf "%.1f\n", 2 * h }'
}
ours_rt() {
  "$bin/grapple-bus-roundtrip" pong --profile state --dds cyclonedds --domain "$domain" --run-id "bm-$$" &
  local pong=$!
  local out
  out="$("$bin/grapple-bus-roundtrip" ping --profile state --dds cyclonedds --domain "$domain" --run-id "bm-$$" --count 5000)"
  kill "$pong" 2>/dev/null || true; wait "$pong" 2>/dev/null || true
  sed -nE 's/.* median ([0-9.]+) us.*/\1/p' <<<"$out"
}
med3() { printf '%s\n' "$@" | sort -g | sed -n 2p; }
cpu0="$(python3 -c 'import os; print(min(os.sched_getaffinity(0)))')"  # the first CPU this script may use
o=(); d=(); d1=()
for i in 1 2 3; do
  o+=("$(ours_rt)"); d+=("$(ddsperf_rt)"); d1+=("$(ddsperf_rt taskset -c "$cpu0")")
done
ours_us="$(med3 "${o[@]}")"
dds_free_us="$(med3 "${d[@]}")"
dds_one_us="$(med3 "${d1[@]}")"
dds_us="$(awk -v a="$dds_free_us" -v b="$dds_one_us" 'BEGIN { printf "%.1f", (a < b ? a : b) }')"
echo "bus state round trip (cyclonedds, wait-set): median ${ours_us} us     (3 runs: ${o[*]})"
echo "ddsperf round trip (waitset mode):           median ${dds_free_us} us     (3 runs: ${d[*]})"
echo "ddsperf round trip, both ends on CPU $cpu0:      median ${dds_one_us} us     (3 runs: ${d1[*]})"
awk -v a="$ours_us" -v b="$dds_free_us" 'BEGIN { printf "ratio bus / ddsperf: %.2f\n", a / b }'
echo "the missions' transport/dp below is against the lower ddsperf figure: ${dds_us} us"
echo

# 2. Missions. The figures come from the summary's "profile" (the plant's and the controller's
# loop timestamps) and its sim time.
mission() {  # scenario tag flags...
  local sc="$1" tag="$2"; shift 2
  "$bin/grapple-launch" "$sc" --json --domain "$domain" --run-id "bm-$$-$tag" --log "$work/$tag.sqlite" "$@" \
    2> "$work/$tag.err" | tail -n 1 > "$work/$tag.json" || true
  python3 - "$work/$tag.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
p = s.get("profile") or {}
# The stepping loop's wall time, without the wait for step 0's command (the mission's start: the
# peers, discovery, the first capture plan; the summary's first_step_wait_ms).
plant = p.get("plant") or {}
span = (plant.get("span_s", 0) - plant.get("first_wait_s", 0)) or float("nan")
print(json.dumps({"outcome": s["outcome"], "digest": s["state_digest"], "steps": p.get("steps"),
                  "steps_per_s": p.get("steps_per_s"), "rtf": s["sim_time_s"] / span,
                  "period_us": p.get("step_period_us"), "plant_compute_us": p.get("plant_compute_us"),
                  "plant_publish_us": p.get("plant_publish_us"), "controller_compute_us": p.get("controller_compute_us"),
                  "controller_publish_us": p.get("controller_publish_us"), "transport_us": p.get("transport_us"),
                  "first_step_wait_ms": p.get("first_step_wait_ms"),
                  "ee_pos": s["max_ee_pos_err_m"], "ee_att": s["max_ee_att_err"], "wall_s": s["wall_time_s"]}))
EOF
}
median_of() {  # key, json lines on stdin
  python3 -c '
import json, sys, statistics
k = sys.argv[1]
v = [json.loads(l)[k] for l in sys.stdin if l.strip()]
print("%.6g" % statistics.median(v))' "$1"
}

scenario="$repo/scenarios/wang7dof-20.yaml"
printf '%-10s %-8s %10s %8s %10s %10s %10s %10s %10s %12s %9s %18s\n' pairing outcome steps/s RTF period_us \
  plant_us ctl_us publish_us transport_us "transport/dp" start_ms digest
# cy-nice0: Cyclone with the off-path participants at the launcher's own priority (grapple-launch
# --off-path-nice 0; the default is 10), the same-run baseline of that choice (docs/performance.md).
# cy-nopin: Cyclone with grapple-launch --cpus off (no CPU placement; the default is auto), the
# same-run baseline of that choice.
pairings=("cyclone:--dds cyclonedds" "fastdds:--dds fastdds" "mixed:--dds cyclonedds --dds-of plant=fastdds,logger=fastdds"
          "cy-nice0:--dds cyclonedds --off-path-nice 0" "cy-nopin:--dds cyclonedds --cpus off")
# Rounds interleave the pairings (cyclone, fastdds, mixed, cyclone, ...): the load of a shared
# machine drifts over minutes, and consecutive runs of one pairing would carry that drift.
for pairing in "${pairings[@]}"; do : > "$work/${pairing%%:*}.lines"; done
for ((r = 0; r < runs; ++r)); do
  for pairing in "${pairings[@]}"; do
    name="${pairing%%:*}"; flags="${pairing#*:}"
    # shellcheck disable=SC2086
    mission "$scenario" "$name-$r" $flags >> "$work/$name.lines"
  done
done
for pairing in "${pairings[@]}"; do
  name="${pairing%%:*}"
  last="$(tail -n 1 "$work/$name.lines")"
  outcome="$(python3 -c 'import json,sys; print(json.loads(sys.argv[1])["outcome"])' "$last")"
  digest="$(python3 -c 'import json,sys; print(json.loads(sys.argv[1])["digest"])' "$last")"
  sps="$(median_of steps_per_s < "$work/$name.lines")"
  rtf="$(median_of rtf < "$work/$name.lines")"
  per="$(median_of period_us < "$work/$name.lines")"
  pc="$(median_of plant_compute_us < "$work/$name.lines")"
  cc="$(median_of controller_compute_us < "$work/$name.lines")"
  pub="$(python3 -c '
import json, sys, statistics
v = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
print("%.1f" % statistics.median([x["plant_publish_us"] + x["controller_publish_us"] for x in v]))' "$work/$name.lines")"
  tr="$(median_of transport_us < "$work/$name.lines")"
  ratio="$(awk -v a="$tr" -v b="$dds_us" 'BEGIN { printf "%.2f", a / b }')"
  start="$(median_of first_step_wait_ms < "$work/$name.lines")"
  printf '%-10s %-8s %10.0f %8.1f %10.1f %10.1f %10.1f %10s %10.1f %12s %9.1f %18s\n' "$name" "$outcome" "$sps" "$rtf" "$per" \
    "$pc" "$cc" "$pub" "$tr" "$ratio" "$start" "$digest"
done
echo "(median of $runs runs each; RTF = sim time / the plant's stepping wall time; transport = period -"
echo " plant compute - controller compute, i.e. publishing, the wire and the wake-ups; transport/dp ="
echo " transport over the ddsperf round trip above; start_ms = the plant's wait for step 0's command,"
echo " once per run: the peers' start, discovery and the first capture plan, left out of the period and RTF)"

# The floor: the same mission with no transport at all, the same cores in one process
# (grapple-analyze mission, docs/in_process.md), measured in this run; the five processes' step
# period against its compute per step.
if [[ -x "$bin/grapple-analyze" ]]; then
  "$bin/grapple-analyze" mission "$scenario" --json 2> /dev/null > "$work/inproc.json" || true
  python3 - "$work/inproc.json" "$work/cyclone.lines" <<'EOF'
import json, statistics, sys
j = json.load(open(sys.argv[1]))
c = sum(j["compute_s"].values())
per_step = 1e6 * c / j["steps"]
cy = statistics.median([json.loads(l)["period_us"] for l in open(sys.argv[2]) if l.strip()])
print(f"\nin one process (grapple-analyze mission): {j['outcome']}, digest {j['state_digest']}, {j['wall_time_s']:.2f} s wall, "
      f"RTF {j['sim_time_s'] / j['wall_time_s']:.1f}, compute {per_step:.1f} us a step "
      f"(plant {1e6 * j['compute_s']['plant'] / j['steps']:.1f}, controller {1e6 * j['compute_s']['controller'] / j['steps']:.1f}); "
      f"the cyclone step period is {cy / per_step:.2f}x that")
EOF
fi

# 3. Control-rate study: wang7dof-20 with control.rate_hz 100, 250, 1000 (sim.dt_s 1 ms: the
# plant steps 10, 4, 1 Bullet steps per control step), cyclonedds.
if [[ "${STUDY:-1}" != 0 ]]; then
  echo
  printf '%-8s %-8s %10s %8s %10s %12s %12s\n' rate_hz outcome steps/s RTF period_us ee_pos_m ee_att
  for rate in 100 250 1000; do
    sed -E "s/^  rate_hz: 100$/  rate_hz: $rate/" "$scenario" > "$repo/scenarios/.bench-rate-$rate-$$.yaml"
    line="$(mission "$repo/scenarios/.bench-rate-$rate-$$.yaml" "rate-$rate" --dds cyclonedds)"
    rm -f "$repo/scenarios/.bench-rate-$rate-$$.yaml"
    python3 -c '
import json, sys
s = json.loads(sys.argv[2])
print("%-8s %-8s %10.0f %8.1f %10.1f %12.3g %12.3g" % (sys.argv[1], s["outcome"], s["steps_per_s"], s["rtf"],
      s["period_us"], s["ee_pos"], s["ee_att"]))' "$rate" "$line"
  done
fi

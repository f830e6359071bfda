#!/usr/bin/env bash
# Round-trip latency over the bus for the 4 (ping vendor -> pong vendor) pairs, 10,000 ping-pongs
# each (state profile, then event profile), then Cyclone's own ddsperf ping/pong on the same
# loopback for reference. Usage: bench/bus/run_roundtrip.sh <build-dir> [count]
# (PROFILES="state" to skip the event profile; WAIT=take to block in Reader::take instead of
# the bus WaitSet.)
# ddsperf prints HALF the round trip as its latency ((t_pong_received - t_ping_sent) / 2,
# process_pong in src/tools/ddsperf/ddsperf.c): the round trips below are twice what it prints.
set -euo pipefail
build="${1:?usage: run_roundtrip.sh <build-dir> [count]}"
count="${2:-10000}"
bin="$build/bin/grapple-bus-roundtrip"
[[ -x "$bin" ]] || { echo "missing $bin (build target grapple-bus-roundtrip)" >&2; exit 1; }
domain=$((150 + $$ % 50))
pong_pid=""
cleanup() { [[ -n "$pong_pid" ]] && kill "$pong_pid" 2>/dev/null || true; }
trap cleanup EXIT
declare -A medians

# state: clock -> actuator_command (synchronous writers); event: mission_status -> contact_event
# (transient-local, paced asynchronous on Fast DDS).
for profile in ${PROFILES:-state event}; do
  for pair in "cyclonedds cyclonedds" "fastdds fastdds" "cyclonedds fastdds" "fastdds cyclonedds"; do
    set -- $pair
    run="rt-$$-$profile-$1-$2"
    "$bin" pong --wait "${WAIT:-waitset}" --profile "$profile" --dds "$2" --domain "$domain" --run-id "$run" &
    pong_pid=$!
    printf '%-34s ' "ping $1 -> pong $2:"
    out="$("$bin" ping --wait "${WAIT:-waitset}" --profile "$profile" --dds "$1" --domain "$domain" --run-id "$run" --count "$count" || echo "(failed)")"
    echo "$out"
    medians["$profile $1 $2"]="$(sed -nE 's/.* median ([0-9.]+) us.*/\1/p' <<<"$out")"
    kill "$pong_pid" 2>/dev/null || true
    wait "$pong_pid" 2>/dev/null || true
    pong_pid=""
  done
done

# ddsperf: Cyclone's own latency tool (topic KS, 12 bytes, reliable), on its own domain, in its
# default listener mode (answers on the receive thread) and in waitset mode (answers on an
# application thread, as grapple-bus-roundtrip does).
dp_domain=$((domain + 1))
declare -A dds_median
for mode in listener waitset; do
  log="/tmp/ddsperf-$$-$mode.log"
  ddsperf -i "$dp_domain" -D 12 pong "$mode" > /dev/null 2>&1 &
  pong_pid=$!
  sleep 0.5
  ddsperf -i "$dp_domain" -D 8 ping "$mode" > "$log" 2>&1 || true
  kill "$pong_pid" 2>/dev/null || true
  wait "$pong_pid" 2>/dev/null || true
  pong_pid=""
  # One statistics line per second; take the last full second.
  line="$(grep -E ' 50% ' "$log" | tail -n 2 | head -n 1 | sed -E 's/^\[[0-9]+\] [0-9.]+ +//' || true)"
  half="$(sed -nE 's/.* 50% ([0-9.]+)us.*/\1/p' <<<"$line")"
  median="$(awk -v h="$half" 'BEGIN { if (h != "") printf "%.1f", 2 * h }')"
  printf '%-24s round trip median %s us (2 x its printed 50%%)   (%s)\n' "ddsperf $mode:" "${median:-?}" "${line:-no output, see $log}"
  dds_median["$mode"]="$median"
done
# The ratios asked for: our state round trips against ddsperf's round trip, same run. Listener
# mode answers on Cyclone's receive thread; waitset mode on an application thread, as ours do.
for pair in "cyclonedds cyclonedds" "fastdds fastdds" "cyclonedds fastdds" "fastdds cyclonedds"; do
  ours="${medians["state $pair"]:-}"
  for mode in listener waitset; do
    if [[ -n "$ours" && -n "${dds_median[$mode]:-}" ]]; then
      awk -v a="$ours" -v b="${dds_median[$mode]}" -v m="$mode" -v p="${pair/ /\/}" \
        'BEGIN { printf "ratio grapple-bus %s state median / ddsperf %s round trip: %.2f\n", p, m, a / b }'
    fi
  done
done

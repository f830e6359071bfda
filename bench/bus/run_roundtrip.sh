#!/usr/bin/env bash
# Round-trip latency over the bus for the 4 (ping vendor -> pong vendor) pairs, 10,000 ping-pongs
# each, then Cyclone's own ddsperf ping/pong on the same loopback for reference.
# Usage: bench/bus/run_roundtrip.sh <build-dir> [count]
set -euo pipefail
build="${1:?usage: run_roundtrip.sh <build-dir> [count]}"
count="${2:-10000}"
bin="$build/bin/grapple-bus-roundtrip"
[[ -x "$bin" ]] || { echo "missing $bin (build target grapple-bus-roundtrip)" >&2; exit 1; }
domain=$((150 + $$ % 50))
pong_pid=""
cleanup() { [[ -n "$pong_pid" ]] && kill "$pong_pid" 2>/dev/null || true; }
trap cleanup EXIT

for pair in "cyclonedds cyclonedds" "fastdds fastdds" "cyclonedds fastdds" "fastdds cyclonedds"; do
  set -- $pair
  run="rt-$$-$1-$2"
  "$bin" pong --dds "$2" --domain "$domain" --run-id "$run" &
  pong_pid=$!
  printf '%-24s ' "ping $1 -> pong $2:"
  "$bin" ping --dds "$1" --domain "$domain" --run-id "$run" --count "$count"
  kill "$pong_pid" 2>/dev/null || true
  wait "$pong_pid" 2>/dev/null || true
  pong_pid=""
done

# ddsperf: Cyclone's latency tool, default topic KS (small), reliable, on its own domain.
dp_domain=$((domain + 1))
ddsperf -i "$dp_domain" -D 12 pong > /dev/null 2>&1 &
pong_pid=$!
sleep 0.5
ddsperf -i "$dp_domain" -D 10 ping > "/tmp/ddsperf-$$.log" 2>&1 || true
kill "$pong_pid" 2>/dev/null || true
wait "$pong_pid" 2>/dev/null || true
pong_pid=""
# ddsperf prints one "rtt" line per second; report the last full-second line's median (50%).
line="$(grep -E ' 50%' "/tmp/ddsperf-$$.log" | tail -n 2 | head -n 1 || true)"
echo "ddsperf ping/pong (Cyclone, loopback): ${line:-no output, see /tmp/ddsperf-$$.log}"

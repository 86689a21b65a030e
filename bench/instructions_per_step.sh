#!/usr/bin/env bash
# Instructions and time per RK4 step of the paper's runs, for every controller and every binary
# given (docs/performance.md, "Instructions per step"). Run by hand, not in CI.
#
#   bench/instructions_per_step.sh [ROVSMC_BINARY...]
#
# Instructions: valgrind's callgrind counts every instruction the process executes, whatever
# the host's load. A run of duration 4 s minus a run of 2 s (each with one log row at its end)
# leaves the instructions of 10,000 RK4 steps: start-up, the scenario, the output files and
# the final row cancel. Time: the median of REPEATS (default 5) runs of the whole 50-s process
# (metrics only, one CSV row), divided by its 250,000 steps; the binaries are interleaved so
# that a change of the host's load hits them alike. Under TIME_PREFIX (e.g. "chrt -f 50") the
# timings run at real-time priority.
#
# Default binary: build/release/rovsmc. Needs valgrind and bash >= 5 (EPOCHREALTIME).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "$#" -eq 0 ]; then set -- build/release/rovsmc; fi
repeats="${REPEATS:-5}"
controllers="${CONTROLLERS:-antsmc ntsmc smc}"
read -r -a time_prefix <<<"${TIME_PREFIX:-}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }

# Instructions executed by `BIN run` of one controller over `duration` simulated seconds.
instructions() {
  local bin=$1 controller=$2 duration=$3
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$bin" run -q \
    --controller "$controller" --set simulation.duration="$duration" \
    --set simulation.settling_time=1 --set simulation.log_interval="$duration" \
    --out "$work/run" 2>/dev/null
  sed -n 's/^summary: //p' "$work/cg.out"
}

declare -A ir wall
for bin in "$@"; do
  for c in $controllers; do
    ir4=$(instructions "$bin" "$c" 4)
    ir2=$(instructions "$bin" "$c" 2)
    ir[$bin,$c]=$(((ir4 - ir2) / 10000))
  done
done
load=$(cut -d' ' -f1-3 /proc/loadavg)
for c in $controllers; do
  for bin in "$@"; do : >"$work/times.$c.${bin//\//_}"; done
  for _ in $(seq "$repeats"); do
    for bin in "$@"; do
      start=$EPOCHREALTIME
      "${time_prefix[@]}" "$bin" run -q --controller "$c" --set simulation.log_interval=50 \
        --out "$work/run"
      end=$EPOCHREALTIME
      awk -v a="$start" -v b="$end" 'BEGIN {print b - a}' >>"$work/times.$c.${bin//\//_}"
    done
  done
  for bin in "$@"; do
    wall[$bin,$c]=$(median <"$work/times.$c.${bin//\//_}" | awk '{printf "%.0f", $1 * 1e9 / 250000}')
  done
done

echo "load average before the timings: $load"
echo
echo "| binary | controller | instructions per step | ns per step (50-s run, median of $repeats) |"
echo "|---|---|---:|---:|"
for bin in "$@"; do
  for c in $controllers; do
    echo "| $bin | $c | ${ir[$bin,$c]} | ${wall[$bin,$c]} |"
  done
done

#!/usr/bin/env bash
# Instructions and time per RK4 step of the paper's runs, for every controller, every
# configuration and every binary given (docs/performance.md, "Instructions per step"). Run by
# hand, not in CI.
#
#   bench/instructions_per_step.sh [ROVSMC_BINARY...]
#   CONFIGS="paper boundary_layer sensor vectored6 heavy wls" CONTROLLERS=antsmc REPEATS=0 \
#     bench/instructions_per_step.sh OLD/rovsmc build/release/rovsmc
#
# Instructions: valgrind's callgrind counts every instruction the process executes, whatever
# the host's load. A run of duration 4 s minus a run of 2 s (each with one log row at its end)
# leaves the instructions of 10,000 RK4 steps: start-up, the scenario, the output files and
# the final row cancel. Time: the median of REPEATS (default 5; 0: no timings) runs of the
# whole 50-s process (metrics only, one CSV row), divided by its 250,000 steps; the binaries are
# interleaved so that a change of the host's load hits them alike. Under TIME_PREFIX (e.g.
# "chrt -f 50") the timings run at real-time priority.
#
# CONFIGS (default "paper") names the configurations, each the paper's run with these
# arguments added (CONTROLLER stands for the controller's name):
#   paper           none
#   boundary_layer  --set controllers.CONTROLLER.law.boundary_layer=0.02 (sat(s / 0.02))
#   sensor          --set sensor.noise_std=0.005 --set sensor.rate_hz=50 (a noisy 50-Hz fix)
#   vectored6       --scenario examples/vehicles/bluerov2_vectored6_scenario.yaml (6 thrusters)
#   heavy           --scenario scenarios/bluerov2_heavy.yaml (the BlueROV2 Heavy, 8 thrusters)
#   wls             --set thrusters.allocation.method=wls (bounded WLS allocation)
#
# Default binary: build/release/rovsmc. Needs valgrind and bash >= 5 (EPOCHREALTIME).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "$#" -eq 0 ]; then set -- build/release/rovsmc; fi
repeats="${REPEATS:-5}"
controllers="${CONTROLLERS:-antsmc ntsmc smc}"
configs="${CONFIGS:-paper}"
read -r -a time_prefix <<<"${TIME_PREFIX:-}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }

# The arguments configuration $1 adds for controller $2 (see the header).
config_arguments() {
  case "$1" in
    paper) ;;
    boundary_layer) echo "--set controllers.$2.law.boundary_layer=0.02" ;;
    sensor) echo "--set sensor.noise_std=0.005 --set sensor.rate_hz=50" ;;
    vectored6) echo "--scenario examples/vehicles/bluerov2_vectored6_scenario.yaml" ;;
    heavy) echo "--scenario scenarios/bluerov2_heavy.yaml" ;;
    wls) echo "--set thrusters.allocation.method=wls" ;;
    *) echo "unknown configuration '$1'; allowed: paper boundary_layer sensor vectored6 heavy wls" >&2
       exit 2 ;;
  esac
}

# Instructions executed by `BIN run` of one controller and configuration over `duration`
# simulated seconds.
instructions() {
  local bin=$1 controller=$2 config=$3 duration=$4 extra
  read -r -a extra <<<"$(config_arguments "$config" "$controller")"
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$bin" run -q \
    --controller "$controller" "${extra[@]}" --set simulation.duration="$duration" \
    --set simulation.settling_time=1 --set simulation.log_interval="$duration" \
    --out "$work/run" 2>/dev/null
  sed -n 's/^summary: //p' "$work/cg.out"
}

declare -A ir wall
for bin in "$@"; do
  for g in $configs; do
    for c in $controllers; do
      ir4=$(instructions "$bin" "$c" "$g" 4)
      ir2=$(instructions "$bin" "$c" "$g" 2)
      ir[$bin,$g,$c]=$(((ir4 - ir2) / 10000))
    done
  done
done
load=$(cut -d' ' -f1-3 /proc/loadavg)
for g in $configs; do
  for c in $controllers; do
    [ "$repeats" -gt 0 ] || break
    read -r -a extra <<<"$(config_arguments "$g" "$c")"
    for bin in "$@"; do : >"$work/times.$g.$c.${bin//\//_}"; done
    for _ in $(seq "$repeats"); do
      for bin in "$@"; do
        start=$EPOCHREALTIME
        "${time_prefix[@]}" "$bin" run -q --controller "$c" "${extra[@]}" \
          --set simulation.log_interval=50 --out "$work/run"
        end=$EPOCHREALTIME
        awk -v a="$start" -v b="$end" 'BEGIN {print b - a}' >>"$work/times.$g.$c.${bin//\//_}"
      done
    done
    for bin in "$@"; do
      wall[$bin,$g,$c]=$(median <"$work/times.$g.$c.${bin//\//_}" |
        awk '{printf "%.0f", $1 * 1e9 / 250000}')
    done
  done
done

echo "load average before the timings: $load"
echo
echo "| binary | configuration | controller | instructions per step | ns per step (50-s run, median of $repeats) |"
echo "|---|---|---|---:|---:|"
for bin in "$@"; do
  for g in $configs; do
    for c in $controllers; do
      echo "| $bin | $g | $c | ${ir[$bin,$g,$c]} | ${wall[$bin,$g,$c]:-} |"
    done
  done
done

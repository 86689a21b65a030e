#!/usr/bin/env bash
# Instructions per update of the sampled-data kernel (SampledController::update, inclusive) and
# per control period (the update and the plant's steps in between), for every binary given
# (docs/performance.md, "Third round"). Run by hand, not in CI.
#
#   bench/kernel_instructions_per_update.sh [ROVSMC_BINARY...]
#
# callgrind of a 100-Hz sampled ANTSMC run (50 RK4 sub-steps per update at the 0.2-ms step):
# the 4-s run minus the 2-s run leaves 200 updates and their periods. Needs valgrind.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "$#" -eq 0 ]; then set -- build/release/rovsmc; fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# Total instructions and SampledController::update's inclusive ones of a run of `duration` s.
measure() {
  local bin=$1 duration=$2
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$bin" run -q \
    --controller antsmc --set controllers.antsmc.rate_hz=100 \
    --set simulation.duration="$duration" --set simulation.settling_time=1 \
    --set simulation.log_interval="$duration" --out "$work/run" 2>/dev/null
  local total update
  total=$(sed -n 's/^summary: //p' "$work/cg.out")
  update=$(callgrind_annotate --inclusive=yes "$work/cg.out" 2>/dev/null |
    awk '/SampledController::update/ && !n++ {gsub(",", "", $1); print $1}')
  echo "$total $update"
}

echo "| binary | instructions per update | per control period |"
echo "|---|---:|---:|"
for bin in "$@"; do
  read -r t4 u4 < <(measure "$bin" 4)
  read -r t2 u2 < <(measure "$bin" 2)
  echo "| $bin | $(((u4 - u2) / 200)) | $(((t4 - t2) / 200)) |"
done

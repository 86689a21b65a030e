#!/usr/bin/env bash
# How the cost of one `rovsmc run` grows with the simulated duration and the log rate
# (docs/performance.md). Prints a Markdown table: the median of N runs of the whole process
# (wall and user CPU time, peak resident memory) and the CSV's size.
#
#   bench/scaling.sh [ROVSMC_BINARY] [REPEATS]
#
# Defaults: build/release/rovsmc, 5 repeats. Needs GNU time (/usr/bin/time, package `time`).
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/release/rovsmc}"
repeats="${2:-5}"
controller="${CONTROLLER:-antsmc}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

median() { sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }

echo "| duration [s] | log interval [s] | rows | CSV [MB] | wall [s] | user [s] | peak RSS [MB] |"
echo "|---:|---:|---:|---:|---:|---:|---:|"
for case in "20 0.001" "50 0.001" "200 0.001" "50 0.0002" "50 0.01" "50 0.1"; do
  read -r duration interval <<<"$case"
  : >"$out/times"
  for _ in $(seq "$repeats"); do
    /usr/bin/time -f "%e %U %M" -o "$out/time" "$bin" run --quiet --controller "$controller" \
      --set simulation.duration="$duration" --set simulation.log_interval="$interval" \
      --out "$out/run"
    cat "$out/time" >>"$out/times"
  done
  csv="$out/run/$controller.csv"
  rows=$(($(wc -l <"$csv") - 1))
  mb=$(awk -v b="$(stat -c %s "$csv")" 'BEGIN {printf "%.1f", b / 1e6}')
  wall=$(cut -d' ' -f1 "$out/times" | median)
  user=$(cut -d' ' -f2 "$out/times" | median)
  rss=$(cut -d' ' -f3 "$out/times" | median | awk '{printf "%.1f", $1 / 1024}')
  echo "| $duration | $interval | $rows | $mb | $wall | $user | $rss |"
done

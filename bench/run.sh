#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Run the benchmarks (Release build) and print the figures that bench/RESULTS.md records.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DSCANFEAT_BUILD_BENCH=ON >/dev/null
out=$(mktemp)
./build/bench/scanfeat_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_format=csv 2>/dev/null > "$out"
echo "median of 5 repetitions (wall time; ns_per_beam where reported):"
grep '_median"' "$out" | grep -v LabPose | awk -F, '{gsub(/"/,"",$1); printf "  %-34s %10.3f %s\n", $1, $3, $5}'
echo "laboratory trajectory, 50 scans of 361 beams (median time of each scan):"
grep 'LabPose/[0-9]*/.*_median"' "$out" | awk -F, '{print $3}' | sort -g |
  awk '{v[NR]=$1} END {printf "  median %.1f us, p90 %.1f us, max %.1f us over %d scans\n", v[int((NR+1)/2)], v[int(NR*0.9)], v[NR], NR}'
rm -f "$out"

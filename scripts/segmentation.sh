#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Reproduce the tables of docs/segmentation.md: every segmenter on simulated indoor and
# outdoor scenes at two noise levels, and on the real CARMEN logs of ../shared/data.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/scanfeat ] || bash scripts/build.sh -DSCANFEAT_BUILD_TESTS=OFF -DSCANFEAT_BUILD_BENCH=OFF
bin=./build/scanfeat
out=out/segmentation
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for scene in laboratory corridor hall street; do
  for sigma in 0.01 0.03; do
    $bin simulate --scene $scene --seed 3 --sigma-range $sigma -o "$tmp/$scene-$sigma" 2>/dev/null
    $bin evaluate "$tmp/$scene-$sigma" --segmenters all --sigma-range $sigma > "$out/$scene-$sigma.md"
  done
done
data=${SCANFEAT_DATA:-../shared/data}
for log in "$data"/carmen/*.log; do
  [ -f "$log" ] || continue
  $bin segment --segmenter all --summary --sigma-range 0.01 "$log" > "$out/real-$(basename "$log" .log).md"
done
bag="$data/rosbag/scans_demo.bag"
[ -f "$bag" ] && $bin segment --segmenter all --summary --sigma-range 0.03 "$bag" > "$out/real-rosbag-scans_demo.md"
for f in "$out"/*.md; do echo "== $(basename "$f" .md)"; cat "$f"; done

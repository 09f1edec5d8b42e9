#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Reproduce the figures of docs/evaluation.md: simulated laboratory and corridor at
# sigma_r = 1 cm and at 2 cm with mixed pixels and dropouts, far posts on the street (10-25 m,
# 1081 beams over 270 deg) and long walls at grazing incidence at both noise levels, and
# 1000-scan Monte Carlo runs of
# a fixed wall, circle, real corner and virtual corner. Writes out/evaluation/*.md.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/scanfeat ] || bash scripts/build.sh -DSCANFEAT_BUILD_TESTS=OFF -DSCANFEAT_BUILD_BENCH=OFF
bin=./build/scanfeat
out=out/evaluation
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for scene in laboratory corridor; do
  $bin simulate --scene $scene --seed 1 -o "$tmp/$scene-1cm" 2>/dev/null
  $bin evaluate "$tmp/$scene-1cm" --json "$out/$scene-1cm.json" > "$out/$scene-1cm.md"
  $bin simulate --scene $scene --seed 1 --sigma-range 0.02 --mixed-pixels 0.5 --dropout 0.02 -o "$tmp/$scene-2cm" 2>/dev/null
  $bin evaluate "$tmp/$scene-2cm" --sigma-range 0.02 --json "$out/$scene-2cm-mixed.json" > "$out/$scene-2cm-mixed.md"
  # How many of the circles any test can tell from a line at each level (docs/evaluation.md;
  # with the Python module, when it is built).
  if [ -d build/python ]; then
    PYTHONPATH=build/python /usr/bin/python3 scripts/circle-detectability.py "$tmp/$scene-1cm" 0.01 \
      > "$out/$scene-1cm-detectability.md"
    PYTHONPATH=build/python /usr/bin/python3 scripts/circle-detectability.py "$tmp/$scene-2cm" 0.02 \
      > "$out/$scene-2cm-mixed-detectability.md"
  fi
done
# Posts and trees (0.25-0.3 m) 10-25 m away on the street, as a 270 deg, 1081-beam scanner sees
# them: at 1 cm, and at 2 cm with mixed pixels at 30 % of the depth jumps and 2 % dropouts.
$bin simulate --scene street --beams 1081 --fov-deg 270 --seed 1 -o "$tmp/street-1081-1cm" 2>/dev/null
$bin evaluate "$tmp/street-1081-1cm" --range 10,25 --json "$out/posts-1cm.json" > "$out/posts-1cm.md"
$bin simulate --scene street --beams 1081 --fov-deg 270 --seed 1 --sigma-range 0.02 --mixed-pixels 0.3 \
  --dropout 0.02 -o "$tmp/street-1081-2cm" 2>/dev/null
$bin evaluate "$tmp/street-1081-2cm" --sigma-range 0.02 --range 10,25 --json "$out/posts-2cm-mixed.json" \
  > "$out/posts-2cm-mixed.md"
if [ -d build/python ]; then
  PYTHONPATH=build/python /usr/bin/python3 scripts/circle-detectability.py "$tmp/street-1081-1cm" 0.01 \
    10,25 > "$out/posts-1cm-detectability.md"
  PYTHONPATH=build/python /usr/bin/python3 scripts/circle-detectability.py "$tmp/street-1081-2cm" 0.02 \
    10,25 > "$out/posts-2cm-mixed-detectability.md"
fi
# Long walls at grazing incidence: the long corridor at 1 cm and at 2 cm with mixed pixels, by
# default and with lines.extend_grazing, and how much of each wall one line holds (with the
# Python module, when it is built).
printf 'lines:\n  extend_grazing: true\n' > "$tmp/extend.yaml"
for noise in "0.01 0 0 1cm" "0.02 0.3 0.02 2cm-mixed"; do
  set -- $noise
  $bin simulate --scene long-corridor --seed 1 --sigma-range $1 --mixed-pixels $2 --dropout $3 \
    -o "$tmp/long-$4" 2>/dev/null
  for variant in default extend; do
    opts=""
    [ $variant = extend ] && opts="--config $tmp/extend.yaml"
    # shellcheck disable=SC2086
    $bin evaluate "$tmp/long-$4" --sigma-range $1 $opts > "$out/long-corridor-$4-$variant.md"
    if [ -d build/python ]; then
      # shellcheck disable=SC2086
      $bin extract "$tmp/long-$4" --sigma-range $1 $opts -o "$tmp/long-$4-$variant.jsonl" 2>/dev/null
      PYTHONPATH=build/python /usr/bin/python3 scripts/wall-coverage.py "$tmp/long-$4" \
        "$tmp/long-$4-$variant.jsonl" $1 > "$out/long-corridor-$4-$variant-coverage.md"
    fi
  done
done
for scene in wall circle corner virtual-corner; do
  $bin simulate --scene $scene --scans 1000 --seed 12345 -o "$tmp/$scene" 2>/dev/null
  $bin evaluate "$tmp/$scene" --json "$out/mc-$scene.json" > "$out/mc-$scene.md"
done
for f in "$out"/*.md; do echo "== $(basename "$f" .md)"; cat "$f"; done

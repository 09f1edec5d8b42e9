#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Reproduce the figures of docs/slam.md: landmark SLAM (ekf and graph) against odometry and the
# ICP baseline on the simulated floor (seeds 1-8, sigma_r = 1 cm, odometry noise
# 0.01,0.001,0.01,0.001) and on every shared real log with the same synthetic odometry noise. The
# EKF's runs also give its smoothed trajectory (--smooth).
# Writes out/slam/*.md, *.json and the summary tables out/slam/summary.md.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/scanfeat ] || bash scripts/build.sh -DSCANFEAT_BUILD_TESTS=OFF -DSCANFEAT_BUILD_BENCH=OFF
bin=./build/scanfeat
data=${SCANFEAT_SHARED_DATA:-../shared/data}/carmen
out=out/slam
noise=0.01,0.001,0.01,0.001
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for seed in 1 2 3 4 5 6 7 8; do
  $bin simulate --scene floor --carmen --seed $seed --odometry-noise $noise -o "$tmp/floor-$seed" 2>/dev/null
  for b in ekf graph; do
    $bin slam "$tmp/floor-$seed/scans.log" --backend $b $([ $b = ekf ] && echo --smooth) --scene floor -o "$out/floor-$seed-$b.jsonl" \
      --map "$out/floor-$seed-$b-map.json" --errors "$out/floor-$seed-$b.json" > "$out/floor-$seed-$b.md"
  done
done
# Real walls are not straight to the millimetre: 0.5 deg, 1 cm and 2 cm of model error.
for log in intel-corrected aces-corrected csail-corrected orebro-corrected mit-csail-robotlaser1; do
  [ -f "$data/$log.log" ] || { echo "scanfeat: $data/$log.log not found (set SCANFEAT_SHARED_DATA)" >&2; exit 2; }
  for b in ekf graph; do
    $bin slam "$data/$log.log" --backend $b $([ $b = ekf ] && echo --smooth) --odometry-noise $noise --seed 1 --model-error 0.5,0.01,0.02 \
      -o "$out/$log-$b.jsonl" --map "$out/$log-$b-map.json" --errors "$out/$log-$b.json" \
      $([ $b = ekf ] && echo --render "$out/$log-$b.png") > "$out/$log-$b.md"
  done
done
/usr/bin/python3 - "$out" > "$out/summary.md" <<'PY'
import json, sys, glob, os
out = sys.argv[1]
def load(name):
    return json.load(open(os.path.join(out, name)))[0]["methods"]
def mapnees(name, cls):
    m = [x for x in json.load(open(os.path.join(out, name)))[0]["map"] if x["class"] == cls]
    return "%.2f (%d of %d)" % (m[0]["nees_per_dof"], m[0]["matched"], m[0]["landmarks"]) if m else "-"
def rpe(m, d):
    r = [x for x in m["rpe"] if x["delta"] == d][0]
    return "%.3f ± %.3f m, %.2f ± %.2f°" % (r["trans_mean"], r["trans_std"], r["rot_mean"] * 57.29578, r["rot_std"] * 57.29578)
print("Simulated floor (554 scans), per seed: ATE position [m] and pose NEES/dof (ekf), ATE of the graph, map size and duplicates.\n")
print("| seed | odometry ATE | ekf ATE | ekf NEES/dof | ekf map lines NEES/dof (matched) | ekf landmarks (duplicates) | ekf smoothed ATE | graph ATE | graph landmarks (duplicates) |")
print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for seed in range(1, 9):
    e, g = load("floor-%d-ekf.json" % seed), load("floor-%d-graph.json" % seed)
    f, s = e[-2], e[-1]  # the filter's row, then its smoothed trajectory's
    print("| %d | %.3f | %.3f | %.2f | %s | %d (%d) | %.3f | %.3f | %d (%d) |" % (seed, e[0]["ate_position"], f["ate_position"],
          f["pose_nees_per_dof"], mapnees("floor-%d-ekf.json" % seed, "line"), f["landmarks"], f["duplicates"],
          s["ate_position"], g[-1]["ate_position"], g[-1]["landmarks"], g[-1]["duplicates"]))
print("\nShared real logs, synthetic odometry noise (0.01, 0.001, 0.01, 0.001), seed 1, model error 0.5°, 1 cm, 2 cm.\n")
print("| log | method | ATE position [m] | aligned [m] | ATE heading [°] | RPE 10 scans | landmarks | time [s] |")
print("|---|---|---:|---:|---:|---:|---:|---:|")
for log in ["intel-corrected", "aces-corrected", "csail-corrected", "orebro-corrected", "mit-csail-robotlaser1"]:
    e, g = load(log + "-ekf.json"), load(log + "-graph.json")
    for m in e[:2] + [e[-2], e[-1], g[-1]]:
        print("| %s | %s | %.3f | %.3f | %.2f | %s | %s | %s |" % (log, m["method"], m["ate_position"], m["ate_position_aligned"], m["ate_heading"] * 57.29578,
              rpe(m, 10), m.get("landmarks", "-"), "%.2f" % m["time_s"] if "time_s" in m else "-"))
PY
cat "$out/summary.md"

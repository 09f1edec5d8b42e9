#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Reproduce docs/slam.md's "Scan-matched motion" figures: every shared real log, seeds 1-3, ekf
# (filtered and smoothed, --smooth) and graph, with odometry alone (--motion odometry) and with
# ICP's steps fused in (--motion icp), the synthetic odometry noise and model error of the main
# table. Writes out/slam-motion/*.json
# and the tables out/slam-motion/summary.md. Takes about two minutes on two cores.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/scanfeat ] || bash scripts/build.sh -DSCANFEAT_BUILD_TESTS=OFF -DSCANFEAT_BUILD_BENCH=OFF
bin=./build/scanfeat
data=${SCANFEAT_SHARED_DATA:-../shared/data}/carmen
out=out/slam-motion
logs="intel-corrected aces-corrected csail-corrected orebro-corrected mit-csail-robotlaser1"
mkdir -p "$out"
for log in $logs; do
  [ -f "$data/$log.log" ] || { echo "scanfeat: $data/$log.log not found (set SCANFEAT_SHARED_DATA)" >&2; exit 2; }
  for motion in odometry icp; do
    for b in ekf graph; do
      for seed in 1 2 3; do
        $bin slam "$data/$log.log" --backend $b $([ $b = ekf ] && echo --smooth) --motion $motion --odometry-noise 0.01,0.001,0.01,0.001 \
          --seed $seed --model-error 0.5,0.01,0.02 -o "$out/$log-$motion-$b-$seed.jsonl" \
          --errors "$out/$log-$motion-$b-$seed.json" > /dev/null &
      done
      wait
    done
  done
done
/usr/bin/python3 - "$out" $logs > "$out/summary.md" <<'PY'
import json, os, sys
out, logs = sys.argv[1], sys.argv[2:]
def rpe(m):
    return [x for x in m["rpe"] if x["delta"] == 10][0]["trans_mean"]
def load(log, motion, b, seed):
    j = json.load(open(os.path.join(out, "%s-%s-%s-%d.json" % (log, motion, b, seed))))[0]
    return j["methods"], j.get("scan_matched_steps")
print("Per run: ATE position [m] / RPE over 10 scans [m]; odometry and ICP alone for reference.\n")
print("| log | seed | odometry | ICP | ekf | ekf, --motion icp (ICP steps used) | ekf smoothed | ekf smoothed, --motion icp | graph | graph, --motion icp (ICP steps used) |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
passes = {}
# The EKF's runs give the filter's row, then the smoothed trajectory's.
variants = (("ekf", "ekf", -2), ("ekf smoothed", "ekf", -1), ("graph", "graph", -1))
for log in logs:
    for seed in (1, 2, 3):
        cells = []
        for name, b, row in variants:
            for motion in ("odometry", "icp"):
                m, used = load(log, motion, b, seed)
                o, i, e = m[0], m[1], m[row]
                ok_ate = e["ate_position"] <= o["ate_position"] / 3 and e["ate_position"] < i["ate_position"]
                ok_rpe = rpe(e) < rpe(i) and rpe(e) < rpe(o)
                key = (name, motion)
                p = passes.setdefault(key, [0, 0, 0])
                p[0] += ok_ate and ok_rpe
                p[1] += ok_ate
                p[2] += ok_rpe
                cell = "%.3f / %.3f" % (e["ate_position"], rpe(e))
                if used is not None and name != "ekf smoothed":
                    cell += " (%d)" % used
                cells.append(cell)
        print("| %s | %d | %.3f / %.3f | %.3f / %.3f | %s |" % (log, seed, o["ate_position"], rpe(o), i["ate_position"], rpe(i), " | ".join(cells)))
print("\nRuns of 15 (5 logs, seeds 1-3) that meet the acceptance: ATE at most a third of odometry's and below ICP's; RPE over 10 scans below both.\n")
print("| back end | motion | ATE and RPE | ATE | RPE |")
print("|---|---|---:|---:|---:|")
for (b, motion), p in passes.items():
    print("| %s | %s | %d | %d | %d |" % (b, motion, p[0], p[1], p[2]))
PY
cat "$out/summary.md"

#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""How much of each visible wall one extracted line holds: per scan of a simulated run, per
wall in view (its true theta, d), the readings within 5 sigma of it, the lines within 3 deg and
10 cm of it, the share of its readings those lines hold, how far the farthest reading and the
farthest line end lie, and the lines' NEES/dof against the wall.

    PYTHONPATH=build/python /usr/bin/python3 scripts/wall-coverage.py SIM_DIR DETECTIONS.jsonl SIGMA
"""
import json
import math
import sys

import numpy as np

import scanfeat


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def main():
    sim, det_path, sigma = sys.argv[1], sys.argv[2], float(sys.argv[3])
    det = {}
    for line in open(det_path):
        d = json.loads(line)
        det[d["source"]] = d
    share, count, nees, far_reading, far_line = [], [], [], [], []
    for line in open(sim + "/ground_truth.jsonl"):
        g = json.loads(line)
        name = g["file"].split("/")[-1]
        xy = np.asarray(next(iter(scanfeat.read(sim + "/" + name))).xy)
        xy = xy[np.isfinite(xy).all(axis=1)]
        walls = {(round(t["theta"], 9), round(t["d"], 9)) for t in g["visible"]["lines"]}
        for th, d in walls:
            on = np.abs(xy[:, 0] * math.cos(th) + xy[:, 1] * math.sin(th) - d) < 5 * sigma
            lines = [q for q in det[name]["lines"]
                     if abs(wrap(q["theta"] - th)) < math.radians(3) and abs(q["d"] - d) < 0.1]
            count.append(len(lines))
            share.append(sum(q["n"] for q in lines) / max(on.sum(), 1))
            far_reading.append(np.hypot(xy[on, 0], xy[on, 1]).max() if on.any() else 0.0)
            far_line.append(max([max(math.hypot(*q["p0"]), math.hypot(*q["p1"])) for q in lines]
                                or [0.0]))
            for q in lines:
                e = np.array([wrap(q["theta"] - th), q["d"] - d])
                nees.append(e @ np.linalg.solve(np.array(q["cov"]), e) / 2)
    count, share = np.array(count), np.array(share)
    print("| walls in view | one line | lines per wall | readings held (mean, min) | "
          "farthest reading | farthest line end | NEES/dof |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    print("| %d | %.2f | %.2f | %.3f, %.3f | %.1f m | %.1f m | %.2f |" % (
        len(count), (count == 1).mean(), count.mean(), share.mean(), share.min(),
        np.mean(far_reading), np.mean(far_line), np.mean(nees)))


if __name__ == "__main__":
    main()

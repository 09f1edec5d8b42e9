#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""NEES of the circles of a small post seen by few readings (docs/evaluation.md, "The minimum for
an honest circle covariance"): a post of radius RHO at range R, 60-62 deg off the scan's axis,
with a wall 1.5 m behind it, 361 beams over 180 deg, Gaussian range noise SIGMA. Writes N PCD
scans, extracts them with build/scanfeat and prints the circles found and their NEES/dof
(median, mean, 95th percentile) against the true post.

Usage: /usr/bin/python3 scripts/small-post-nees.py [N R RHO SIGMA] (default 300 6.6 0.15 0.02)
"""
import json
import math
import os
import random
import subprocess
import sys
import tempfile

import numpy as np

N, R, RHO, SIGMA = 300, 6.6, 0.15, 0.02
if len(sys.argv) == 5:
    N, R, RHO, SIGMA = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
BEAMS = 361
BIN = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "scanfeat")

HEADER = ("VERSION 0.7\nFIELDS x y z range bearing intensity\nSIZE 4 4 4 4 4 4\n"
          "TYPE F F F F F F\nCOUNT 1 1 1 1 1 1\nWIDTH {0}\nHEIGHT 1\n"
          "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {0}\nDATA ascii\n")


def scan(rnd, cx, cy):
    """Ranges of one scan: the post, else the wall behind it, else no return."""
    rows = []
    for i in range(BEAMS):
        phi = -math.pi / 2 + math.pi * i / (BEAMS - 1)
        c, s = math.cos(phi), math.sin(phi)
        r = (cy + 1.5) / s if s > 0.05 else float("nan")
        b = c * cx + s * cy
        disc = b * b - (cx * cx + cy * cy - RHO * RHO)
        if disc >= 0 and b - math.sqrt(disc) > 0 and not (b - math.sqrt(disc) >= r):
            r = b - math.sqrt(disc)
        if r == r and r < 30:
            r += rnd.gauss(0, SIGMA)
            rows.append((r * c, r * s, 0.0, r, phi, 0.0))
        else:
            rows.append((float("nan"),) * 4 + (phi, 0.0))
    return rows


def main():
    rnd = random.Random(7)
    truth = []
    with tempfile.TemporaryDirectory() as out:
        for t in range(N):
            a = math.radians(60) + rnd.uniform(0, math.radians(2))
            cx, cy = R * math.cos(a), R * math.sin(a)
            with open(os.path.join(out, "scan_%04d.pcd" % t), "w") as f:
                f.write(HEADER.format(BEAMS))
                for p in scan(rnd, cx, cy):
                    f.write(" ".join("%.7g" % v for v in p) + "\n")
            truth.append((cx, cy))
        lines = subprocess.run([BIN, "extract", out, "--sigma-range", str(SIGMA)],
                               capture_output=True, text=True, check=True).stdout.splitlines()
    nees, readings = [], []
    for (cx, cy), line in zip(truth, lines):
        found = [c for c in json.loads(line)["circles"]
                 if math.hypot(c["xc"] - cx, c["yc"] - cy) < max(0.1, 0.5 * RHO)]
        if not found:
            continue
        c = found[0]
        e = np.array([c["xc"] - cx, c["yc"] - cy, c["rho"] - RHO])
        nees.append(float(e @ np.linalg.solve(np.array(c["cov"]), e)) / 3)
        readings.append(c["n"])
    v = np.array(nees)
    print("post rho %.2f m at %.1f m, sigma %.3f m: circles in %d of %d scans, %.1f readings"
          % (RHO, R, SIGMA, len(v), N, np.mean(readings)))
    print("NEES/dof median %.2f, mean %.2f, 95th percentile %.1f"
          % (np.median(v), v.mean(), np.percentile(v, 95)))


if __name__ == "__main__":
    main()

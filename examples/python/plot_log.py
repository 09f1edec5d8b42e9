#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Draw the landmarks of every scan of a log in the world frame (the log's corrected poses) with
matplotlib, into a PNG.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/plot_log.py \
        data/carmen/intel-corrected-excerpt.log out.png
"""
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import scanfeat


def world(pose, xy):
    """Points of the sensor frame in the world frame of the pose (x, y, theta)."""
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return np.c_[pose[0] + c * xy[:, 0] - s * xy[:, 1], pose[1] + s * xy[:, 0] + c * xy[:, 1]]


def main(log, out):
    ex = scanfeat.Extractor()
    fig, ax = plt.subplots(figsize=(8, 8))
    counts = {"lines": 0, "corners": 0, "circles": 0}
    for rec in scanfeat.read(log):
        if rec.pose is None or rec.ranges is None:
            continue
        lm = ex.extract_record(rec)
        phi = rec.angle_min + rec.angle_increment * np.arange(len(rec.ranges))
        pts = world(rec.pose, np.c_[rec.ranges * np.cos(phi), rec.ranges * np.sin(phi)])
        ax.plot(pts[:, 0], pts[:, 1], ",", color="0.7")
        for p0, p1 in zip(world(rec.pose, lm.lines.p0), world(rec.pose, lm.lines.p1)):
            ax.plot([p0[0], p1[0]], [p0[1], p1[1]], "-", color="tab:blue", lw=1)
        if len(lm.corners.x):
            c = world(rec.pose, np.c_[lm.corners.x, lm.corners.y])
            ax.plot(c[:, 0], c[:, 1], "o", ms=3, color="tab:red")
        for xc, yc, rho in zip(lm.circles.xc, lm.circles.yc, lm.circles.rho):
            cx, cy = world(rec.pose, np.array([[xc, yc]]))[0]
            ax.add_patch(plt.Circle((cx, cy), rho, fill=False, color="tab:green"))
        counts["lines"] += len(lm.lines.theta)
        counts["corners"] += len(lm.corners.x)
        counts["circles"] += len(lm.circles.rho)
    ax.set_aspect("equal")
    ax.set_title("%s: %d lines, %d corners, %d circles" % (log.split("/")[-1], counts["lines"],
                                                          counts["corners"], counts["circles"]))
    fig.savefig(out, dpi=100)
    print("%s: %s" % (out, ", ".join("%d %s" % (v, k) for k, v in counts.items())))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_log.py LOG OUT.png")
    main(sys.argv[1], sys.argv[2])

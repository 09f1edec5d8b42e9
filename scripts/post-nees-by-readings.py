#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Circle NEES/dof by number of readings (docs/evaluation.md, "The minimum for an honest circle
covariance"): a 0.25 m post alone at 2 to 20 m, 1081 beams at 0.25 deg steps, 400 scans at each
range, Gaussian range noise of 1 and 2 cm, extracted with circles.second_order_covariance off
and on. The scene of LandmarkPipeline.ACirclesCovarianceIsHonestFromEnoughReadings, drawn with
numpy's generator (seed SEED) instead of the test's.

    PYTHONPATH=build/python /usr/bin/python3 scripts/post-nees-by-readings.py [SEED] (default 9)
"""
import math
import sys

import numpy as np

import scanfeat


def main():
    seed = int(sys.argv[1]) if len(sys.argv) > 1 else 9
    step, start, radius = math.radians(0.25), -math.radians(135.0), 0.25
    c = np.cos(start + step * np.arange(1081))
    for sigma in (0.01, 0.02):
        for second in (False, True):
            ex = scanfeat.Extractor({"noise": {"sigma_range": sigma},
                                     "circles": {"second_order_covariance": second}})
            rng = np.random.default_rng(seed)
            by_n = {}
            for dist in (2, 3, 4, 5, 6, 8, 10, 12, 14, 17, 20):
                b = dist * c
                disc = b * b - (dist * dist - radius * radius)
                hit = (disc >= 0) & (b > 0)
                for _ in range(400):
                    r = np.full(c.size, np.nan)
                    r[hit] = b[hit] - np.sqrt(disc[hit]) + rng.normal(0.0, sigma, hit.sum())
                    circles = ex.extract(r, start, step).circles
                    for i in range(len(circles.xc)):
                        e = np.array([circles.xc[i] - dist, circles.yc[i], circles.rho[i] - radius])
                        n = int(circles.n[i])
                        key = "%d" % n if n < 13 else ("13-19" if n < 20 else "20+")
                        by_n.setdefault(key, []).append(e @ np.linalg.solve(circles.cov[i], e) / 3)
            order = sorted(by_n, key=lambda k: int(k.split("-")[0].rstrip("+")))
            print("sigma %.2f m, second order %s: readings: NEES/dof (circles)  %s" % (
                sigma, "on " if second else "off", "  ".join(
                    "%s: %.2f (%d)" % (k, np.mean(by_n[k]), len(by_n[k])) for k in order)))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""How many of a simulated scene's circles any test can tell from a line (docs/evaluation.md,
"What the noise allows a detector").

For each visible circle of the ground truth written by `scanfeat simulate`, the noise-free ranges
of its readings (the beams of its run whose reading lies within 3 sigma of the true circle: not
a dropout, not a mixed pixel) are compared with the line that explains them best in the range
noise model. Their misfit, lambda = min over lines of sum ((r_line - r_true) / sigma)^2, is the
non-centrality of the likelihood-ratio statistic of circle against line (a circle with one more
parameter, a line its limit as the radius grows), which is then chi-square with 1 dof and
non-centrality lambda. A test that takes the circle where the statistic exceeds T (so takes a
flat object of the same readings for a circle with the chi-square tail probability of T) finds
the circle with probability P(chi2_1(lambda) > T). Multiplied by the chance that an unbiased
estimate with the true covariance lies within the evaluator's tolerances (the attainable r,
4096 draws per circle), and averaged over the visible circles, this bounds the r of every
detector that makes that choice by that test, whatever else it does well.

Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/circle-detectability.py DIR SIGMA [LO,HI]
(LO,HI: keep only circles whose centre lies LO to HI metres from the sensor, as
`scanfeat evaluate --range`.)
"""
import json
import math
import os
import sys

import numpy as np

import scanfeat

THRESHOLDS = [(2.0, "Akaike's 2"), (3.841, "3.84 (5 %)"), (6.635, "6.63 (1 %)")]


def load_scan(path):
    """(range, bearing) per beam of a scan written by `scanfeat simulate`, read by the project's
    reader: a cloud in the sensor frame, one point per beam (NaN for a no-return)."""
    xy = np.asarray(next(iter(scanfeat.read(path))).xy, dtype=float)
    if xy.ndim != 2 or xy.shape[1] != 2:
        raise ValueError("%s: not a cloud of 2-D points" % path)
    return np.hypot(xy[:, 0], xy[:, 1]), np.arctan2(xy[:, 1], xy[:, 0])


def circle_range(phi, xc, yc, rho):
    """Range along bearing phi to the circle's near side (NaN where the beam misses it)."""
    c, s = np.cos(phi), np.sin(phi)
    b = c * xc + s * yc
    disc = b * b - (xc * xc + yc * yc - rho * rho)
    return np.where(disc >= 0, b - np.sqrt(np.maximum(disc, 0)), np.nan)


def line_misfit(r, phi, sigma):
    """min over lines (theta, d) of sum ((d / cos(phi - theta) - r) / sigma)^2: for each theta the
    best d is a weighted mean, so only theta is searched (a grid, then a finer one)."""
    x, y = r * np.cos(phi), r * np.sin(phi)

    def cost(theta):
        w = np.cos(phi - theta)  # the range of the line at phi is d / w
        if np.any(w <= 1e-3):
            return np.inf
        # (d / w - r)^2 = (d - r w)^2 / w^2: weighted least squares in d.
        q, wt = r * w, 1.0 / (w * w)
        d = np.sum(wt * q) / np.sum(wt)
        return np.sum(wt * (d - q) ** 2) / sigma ** 2

    # Start from the normal of the chord, facing the sensor side.
    cx, cy = x[-1] - x[0], y[-1] - y[0]
    t0 = math.atan2(cx, -cy)
    if math.cos(t0) * x.mean() + math.sin(t0) * y.mean() < 0:
        t0 += math.pi
    best_t, best = t0, cost(t0)
    for span, steps in ((math.radians(60), 241), (math.radians(1), 201), (math.radians(0.01), 201)):
        for t in np.linspace(best_t - span, best_t + span, steps):
            v = cost(t)
            if v < best:
                best_t, best = t, v
    return best


def power(lam, t):
    """P(chi-square, 1 dof, non-centrality lam > t)."""
    a, b = math.sqrt(lam), math.sqrt(t)
    return 0.5 * math.erfc((b - a) / math.sqrt(2)) + 0.5 * math.erfc((b + a) / math.sqrt(2))


def attainable(c, draws):
    """Chance that an error drawn from the true covariance stays within the tolerances."""
    cov = np.array(c["cov"], dtype=float)
    try:
        e = draws @ np.linalg.cholesky(cov).T
    except np.linalg.LinAlgError:
        return 0.0
    rho = c["rho"]
    ok = (np.hypot(e[:, 0], e[:, 1]) <= max(0.1, rho / 2)) & \
         (np.abs(e[:, 2]) <= max(0.05, 0.3 * rho))
    return float(ok.mean())


def misfits(root, sigma, lo, hi):
    """The line misfit and the attainable chance of every visible circle LO to HI m away."""
    draws = np.random.default_rng(1).standard_normal((4096, 3))
    lams, att = [], []
    truth = os.path.join(root, "ground_truth.jsonl")
    with open(truth) as f:
        for number, line in enumerate(f, 1):
            try:
                t = json.loads(line)
                circles = [c for c in t["visible"]["circles"]
                           if lo <= math.hypot(c["xc"], c["yc"]) <= hi]
                if not circles:
                    continue
                rng, phi = load_scan(os.path.join(root, t["file"]))
                for c in circles:
                    k = np.arange(c["first"], c["last"] + 1)
                    true = circle_range(phi[k], c["xc"], c["yc"], c["rho"])
                    keep = np.isfinite(rng[k]) & np.isfinite(true) & \
                        (np.abs(rng[k] - true) <= 3 * sigma)
                    lams.append(line_misfit(true[keep], phi[k][keep], sigma)
                                if keep.sum() >= 3 else 0.0)
                    att.append(attainable(c, draws))
            except scanfeat.InputError as e:
                raise ValueError("%s: %s" % e.args) from e
            except (ValueError, KeyError, IndexError, TypeError, StopIteration) as e:
                raise ValueError("%s:%d: not a ground truth line of 'scanfeat simulate' (%s)" %
                                 (truth, number, e)) from e
    return np.array(lams), np.array(att)


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    root = sys.argv[1]
    try:
        sigma = float(sys.argv[2])
        lo, hi = (0.0, math.inf) if len(sys.argv) == 3 else map(float, sys.argv[3].split(","))
        if not sigma > 0:
            raise ValueError("SIGMA must be positive")
        lams, att = misfits(root, sigma, lo, hi)
    except (OSError, ValueError) as e:
        sys.exit("circle-detectability: %s" % e)
    n = len(lams)
    if n == 0:
        sys.exit("circle-detectability: %s: no visible circles" % root)
    print("%s: %d visible circles; line misfit lambda: median %.1f, quartiles %.1f-%.1f" %
          (os.path.basename(os.path.normpath(root)), n, np.median(lams),
           np.percentile(lams, 25), np.percentile(lams, 75)))
    print("attainable r (estimation alone) %.3f" % att.mean())
    print()
    print("| circle taken above | flat objects taken for circles | circles told from a line | "
          "bound on r |")
    print("|---|---:|---:|---:|")
    for t, name in THRESHOLDS:
        p = np.array([power(v, t) for v in lams])
        print("| %s | %.1f %% | %.3f | %.3f |" %
              (name, 100 * power(0.0, t), p.mean(), (p * att).mean()))


if __name__ == "__main__":
    main()

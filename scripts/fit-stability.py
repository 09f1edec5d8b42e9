#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Fit the line stability model of include/scanfeat/landmarks/line_quality.h.

Reads the JSON Lines of `scanfeat repeatability --rule all --per-line FILE` (every line of a
scan with a next scan, its quality figure, and whether the next scan found it again), fits a
logistic regression on the training logs by Newton's method (a small ridge keeps it defined),
and prints the weights for kLineStabilityWeights with the area under the ROC curve on the
training and the held-out logs.

    ./build/scanfeat repeatability --rule all ../shared/data/carmen/*.log --per-line lines.jsonl
    /usr/bin/python3 scripts/fit-stability.py lines.jsonl
"""
import json
import sys

import numpy as np

TRAIN = ("intel-corrected.log", "aces-corrected.log")
NAMES = ["intercept", "log readings", "log extent", "log residual"]


def inputs(r):
    # As lineStabilityInputs() in src/landmarks/line_quality.cpp.
    return [1.0,
            np.log(max(r["readings"], 1)),
            np.log(max(r["extent"], 1e-3)),
            np.log(max(r["residual"], 1e-4))]


def fit(X, y, ridge=1e-3):
    w = np.zeros(X.shape[1])
    for _ in range(50):
        p = 1.0 / (1.0 + np.exp(-X @ w))
        g = X.T @ (p - y) + ridge * w
        H = (X * (p * (1 - p))[:, None]).T @ X + ridge * np.eye(X.shape[1])
        step = np.linalg.solve(H, g)
        w -= step
        if np.abs(step).max() < 1e-10:
            break
    return w


def auc(score, y):
    order = np.argsort(score, kind="mergesort")
    s, yy = score[order], y[order]
    wins, lost_below, i = 0.0, 0.0, 0
    while i < len(s):
        j = i
        while j < len(s) and s[j] == s[i]:
            j += 1
        f = yy[i:j].sum()
        l = (j - i) - f
        wins += f * (lost_below + 0.5 * l)
        lost_below += l
        i = j
    found, lost = y.sum(), len(y) - y.sum()
    return wins / (found * lost) if found and lost else 0.5


def main():
    rows = [json.loads(l) for l in open(sys.argv[1])]
    X = np.array([inputs(r) for r in rows])
    y = np.array([1.0 if r["found"] else 0.0 for r in rows])
    src = np.array([r["source"] for r in rows])
    train = np.isin(src, TRAIN)
    w = fit(X[train], y[train])
    print("const std::array<double, 4> kLineStabilityWeights = {%s};" %
          ", ".join("%.4f" % v for v in w))
    for n, v in zip(NAMES, w):
        print("  %-16s %+.4f" % (n, v))
    p = 1.0 / (1.0 + np.exp(-X @ w))
    print("\n| logs | lines | found again | AUC | mean score |")
    print("|---|---:|---:|---:|---:|")
    groups = [("training: " + ", ".join(t.replace(".log", "") for t in TRAIN), train),
              ("held out: the others", ~train)]
    for s in sorted(set(src)):
        groups.append((s.replace(".log", ""), src == s))
    for name, m in groups:
        print("| %s | %d | %.3f | %.3f | %.3f |" % (name, m.sum(), y[m].mean(), auc(p[m], y[m]),
                                                   p[m].mean()))


if __name__ == "__main__":
    main()

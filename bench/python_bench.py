#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Python bindings: call overhead on a 361-beam scan and scaling over threads.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py

Overhead: the wall time of Extractor.extract from Python minus the C++ extraction time the
library reports for the same call (Landmarks.time_us), medians over many calls of the laboratory
scans and of the CSAIL excerpt's. Threads: scans per second of 4 threads (an extractor each)
over those of one, on the same scans.
"""
import os
import statistics
import threading
import time

import numpy as np

import scanfeat

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def scans():
    out = []
    for rec in scanfeat.read(os.path.join(SRC, "data", "carmen", "csail-corrected-excerpt.log")):
        out.append((np.asarray(rec.ranges), rec.angle_min, rec.angle_increment))
    return out


def overhead(data, rounds=200):
    ex = scanfeat.Extractor()
    wall, cpp = [], []
    for _ in range(rounds):
        for r, a0, inc in data:
            t0 = time.perf_counter()
            lm = ex.extract(r, a0, inc)
            wall.append((time.perf_counter() - t0) * 1e6)
            cpp.append(lm.time_us)
    w, c = statistics.median(wall), statistics.median(cpp)
    return w, c


def throughput(data, threads, batch, seconds=3.0):
    """Scans per second of `threads` threads, an extractor each, calling extract() per scan
    (batch False) or extract_many() on the whole excerpt (batch True)."""
    counts = [0] * threads
    stop = time.perf_counter() + seconds
    rows = [r for r, _, _ in data]
    a0, inc = data[0][1], data[0][2]

    def work(k):
        ex = scanfeat.Extractor()
        n = 0
        while time.perf_counter() < stop:
            if batch:
                ex.extract_many(rows, a0, inc)
            else:
                for r, a, i in data:
                    ex.extract(r, a, i)
            n += len(data)
        counts[k] = n

    t0 = time.perf_counter()
    ts = [threading.Thread(target=work, args=(k,)) for k in range(threads)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    return sum(counts) / (time.perf_counter() - t0)


def main():
    data = scans()
    w, c = overhead(data)
    print("361-beam CSAIL scans: Python call %.1f us, C++ extraction %.1f us, overhead %.1f us "
          "(%.1f %%)" % (w, c, w - c, 100 * (w - c) / c))
    for batch in (False, True):
        one = throughput(data, 1, batch)
        four = throughput(data, 4, batch)
        print("%s: 1 thread %.0f scans/s, 4 threads %.0f scans/s (%.2fx) on %d cores"
              % ("extract_many, 30 scans a call" if batch else "extract, one scan a call", one,
                 four, four / one, os.cpu_count()))


if __name__ == "__main__":
    main()

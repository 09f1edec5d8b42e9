#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Extract every scan of a list of logs on a Dask cluster, one task per log, writing one JSON
Lines file per log, byte for byte what `scanfeat extract --no-timing LOG` writes.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/dask_batch.py OUT_DIR LOG...
    ... --scheduler tcp://host:8786   # a running cluster instead of a LocalCluster

Each worker imports scanfeat and builds its own extractor (extractors are not shared between
threads); the C++ code releases the GIL, so threaded workers run in parallel.
"""
import argparse
import os

from dask.distributed import Client, LocalCluster


def extract_log(path, out_dir, params):
    import scanfeat  # on the worker

    ex = scanfeat.Extractor(scanfeat.Params(params))
    out = os.path.join(out_dir, os.path.basename(path) + ".jsonl")
    n = 0
    with open(out + ".tmp", "w") as f:
        for rec in scanfeat.read(path):
            f.write(ex.extract_record(rec).to_json(timing=False) + "\n")
            n += 1
    os.replace(out + ".tmp", out)
    return path, out, n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("logs", nargs="+")
    ap.add_argument("--scheduler", help="address of a running scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--sigma-range", type=float, default=0.01)
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    params = {"noise": {"sigma_range": a.sigma_range}}
    cluster = None if a.scheduler else LocalCluster(n_workers=a.workers, threads_per_worker=1,
                                                    processes=True, dashboard_address=None)
    with Client(a.scheduler or cluster) as client:
        futures = [client.submit(extract_log, os.path.abspath(p), os.path.abspath(a.out_dir),
                                 params, pure=False) for p in a.logs]
        for path, out, n in client.gather(futures):
            print("%s: %d scans -> %s" % (path, n, out))
    if cluster is not None:
        cluster.close()


if __name__ == "__main__":
    main()

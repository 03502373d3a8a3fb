#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""numpy peer of the CE+MI tables, the way a pvpython user would write it: np.histogram2d
of the two volumes (256 bins), then marginal, joint and conditional entropies and the
mutual information. Reads the raw int16 arrays that `InfoFusionBenchmarks
--write-workloads` writes ($INFOFUSION_BENCH_DIR, default /tmp), for the thesis size and
8x. Prints one JSON line per size with the median of the runs in milliseconds.

    pvpython Benchmarks/numpy_peer.py [--runs 7] [--dir /tmp] [--sizes thesis 8x]
"""
import argparse
import json
import os
import statistics
import time

import numpy as np


def measures(a, b, bins):
    joint, _, _ = np.histogram2d(a, b, bins=bins)
    p = joint / joint.sum()
    pa = p.sum(axis=1)
    pb = p.sum(axis=0)

    def entropy(q):
        q = q[q > 0]
        return -np.sum(q * np.log2(q))

    ha, hb, hab = entropy(pa), entropy(pb), entropy(p.ravel())
    return {"H(A)": ha, "H(B)": hb, "H(A,B)": hab, "H(B|A)": hab - ha, "H(A|B)": hab - hb,
            "I(A;B)": ha + hb - hab}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--dir", default=os.environ.get("INFOFUSION_BENCH_DIR", "/tmp"))
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--bins", type=int, default=256)
    parser.add_argument("--sizes", nargs="+", default=["thesis", "8x"])
    args = parser.parse_args()
    for size in args.sizes:
        base = os.path.join(args.dir, "infofusion_%s_" % size)
        with open(base + "shape.txt") as f:
            shape = [int(x) for x in f.read().split()]
        a = np.fromfile(base + "T1.i16", dtype=np.int16)
        b = np.fromfile(base + "FLAIR.i16", dtype=np.int16)
        assert a.size == b.size == shape[0] * shape[1] * shape[2]
        times = []
        result = None
        for _ in range(args.runs):
            t0 = time.perf_counter()
            result = measures(a, b, args.bins)
            times.append((time.perf_counter() - t0) * 1e3)
        print(json.dumps({"peer": "numpy histogram2d CE+MI", "size": size, "numpy": np.__version__,
                          "voxels": int(a.size), "bins": args.bins, "runs": args.runs,
                          "median_ms": statistics.median(times), "min_ms": min(times),
                          "measures": result}), flush=True)


if __name__ == "__main__":
    main()

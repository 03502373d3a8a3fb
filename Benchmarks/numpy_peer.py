#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""numpy peer of the CE+MI tables, the way a pvpython user would write it: np.histogram2d
of the two thesis-size volumes (256 bins), then marginal, joint and conditional entropies
and the mutual information. Reads the raw int16 arrays that InfoFusionBenchmarks writes
($INFOFUSION_BENCH_DIR, default /tmp). Prints the median of the runs in milliseconds.

    pvpython Benchmarks/numpy_peer.py [--runs 7] [--dir /tmp]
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
    args = parser.parse_args()
    base = os.path.join(args.dir, "infofusion_thesis_")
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
    print(json.dumps({"peer": "numpy histogram2d CE+MI", "numpy": np.__version__,
                      "voxels": int(a.size), "bins": args.bins, "runs": args.runs,
                      "median_ms": statistics.median(times), "min_ms": min(times),
                      "measures": result}))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Prints the medians of a Google Benchmark JSON file (ms) and the numpy peer beside them.
    python3 Benchmarks/summarize.py out.json [numpy.json]"""
import json
import sys


def main():
    with open(sys.argv[1]) as f:
        data = json.load(f)
    print("%-72s %12s  %s" % ("benchmark (median)", "ms", "counters"))
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name = b.get("run_name", b["name"])
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
        if b.get("error_occurred"):
            print("%-72s %12s  %s" % (name, "ERROR", b.get("error_message", "")))
            continue
        extra = " ".join("%s=%.4g" % (k, b[k]) for k in ("table_bytes", "distinct_triples",
                                                        "mattes_value") if k in b)
        print("%-72s %12.2f  %s" % (name, b["real_time"] * scale, extra))
    if len(sys.argv) > 2:
        with open(sys.argv[2]) as f:
            for line in f.read().strip().splitlines():
                peer = json.loads(line)
                print("%-72s %12.2f" % ("numpy_peer histogram2d CE+MI (%s, %d bins)"
                                        % (peer.get("size", "thesis"), peer["bins"]),
                                        peer["median_ms"]))


if __name__ == "__main__":
    main()

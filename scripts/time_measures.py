"""First timings of the measures on the stroke pair (T1 = A, FLAIR = B) through the
filters, at 1 and 2 threads. Not a benchmark harness (that is a later issue). Two figures:
the first execution of a fresh filter (fresh output arrays: page faults included) and the
median re-execution after Bins changed (every measure recomputed, output arrays reused).
Both include ParaView's own bookkeeping after an update (array ranges etc.).

    pvpython scripts/time_measures.py --plugin build/lib/.../InfoFusion.so --data ../shared/data
"""
import argparse
import os
import statistics
import time

from paraview import simple

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--data", required=True)
parser.add_argument("--bins", type=int, default=256)
parser.add_argument("--repeats", type=int, default=5)
args = parser.parse_args()
simple.LoadPlugin(args.plugin, ns=globals())

t1 = simple.OpenDataFile(os.path.join(args.data, "stroke_T1.nii.gz"))
flair = simple.OpenDataFile(os.path.join(args.data, "stroke_FLAIR.nii.gz"))
t1.UpdatePipeline()
flair.UpdatePipeline()


def first_execution(make):
    times = []
    for _ in range(args.repeats):
        proxy = make()
        start = time.perf_counter()
        proxy.UpdatePipeline()
        times.append(time.perf_counter() - start)
        simple.Delete(proxy)
    return statistics.median(times)


def re_execution(make):
    proxy = make()
    proxy.UpdatePipeline()
    times = []
    for i in range(args.repeats):
        proxy.Bins = args.bins + (1 if i % 2 == 0 else 0)  # invalidates the cache
        start = time.perf_counter()
        proxy.UpdatePipeline()
        times.append(time.perf_counter() - start)
    simple.Delete(proxy)
    return statistics.median(times)


for threads in (1, 2):
    row = []
    for label, timer in (("first execution", first_execution), ("re-execution", re_execution)):
        channel = timer(lambda: InformationMeasures(InputA=t1, InputB=flair, Bins=args.bins,  # noqa: F821
                                                    HigherOrder=0, NumberOfThreads=threads))
        everything = timer(lambda: InformationMeasures(InputA=t1, InputB=flair, Bins=args.bins,  # noqa: F821
                                                       HigherOrder=1, NumberOfThreads=threads))
        row.append(f"{label}: CE+MI {channel * 1000:.1f} ms, ER+EE of both models "
                   f"{(everything - channel) * 1000:.1f} ms (whole filter {everything * 1000:.1f} ms)")
    print(f"threads {threads}: " + "; ".join(row) + f"; 2.78 M voxels, about {args.bins} bins")

"""First timings of the measures on the stroke pair (T1 = A, FLAIR = B) through the
filters, at 1 and 2 threads. Not a benchmark harness (that is a later issue): the median
of a few re-executions of a fresh filter each time, so no cache is involved.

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


def timed(make):
    times = []
    for _ in range(args.repeats):
        proxy = make()
        start = time.perf_counter()
        proxy.UpdatePipeline()
        times.append(time.perf_counter() - start)
        simple.Delete(proxy)
    return statistics.median(times)


for threads in (1, 2):
    channel = timed(lambda: InformationMeasures(InputA=t1, InputB=flair, Bins=args.bins,  # noqa: F821
                                                HigherOrder=0, NumberOfThreads=threads))
    everything = timed(lambda: InformationMeasures(InputA=t1, InputB=flair, Bins=args.bins,  # noqa: F821
                                                   HigherOrder=1, NumberOfThreads=threads))
    print(f"threads {threads}: CE+MI (quantize, joint histogram, tables, 4 maps) {channel * 1000:.1f} ms; "
          f"ER+EE of both models {(everything - channel) * 1000:.1f} ms "
          f"(whole filter with HigherOrder {everything * 1000:.1f} ms), "
          f"124x160x140 = 2.78 M voxels, {args.bins} bins")

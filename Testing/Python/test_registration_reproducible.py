"""Reproducibility: the same inputs give the same transform, to the last printed digit
(17 significant digits), on two runs and with 1 and 2 threads, for both transform types.
Also: progress is reported per iteration, the orientation search's included, and an abort stops
the run early, in the pyramid and in the search."""
import time

import numpy as np

from infofusion_testing import MessageCapture, point_array
from infofusion_registration import matrix_text, pet_moved, register, start_pair_test

args, simple, check, (t1_reader, t1), (_, pet) = start_pair_test(
    globals(), "spm_avg152T1.nii.gz", "spm_PET.nii.gz")
moving = pet_moved(t1, pet)[1].source()
SETTINGS = dict(Levels=3, Iterations=60, SamplingPercentage=10.0)

for kind in ("Rigid", "Affine"):
    runs = {}
    threads_list = (0, 0, 1, 2) if kind == "Rigid" else (1, 2)
    for n, threads in enumerate(threads_list):
        _, output, transform, seconds = register(MultimodalRegistration, t1_reader, moving, TransformType=kind,
                                                 NumberOfThreads=threads, **SETTINGS)
        metric = output.GetFieldData().GetArray("MetricValue").GetTuple1(0)
        values = point_array(output, output.GetPointData().GetScalars().GetName()).copy()
        label = f"{kind}, run {n + 1}, NumberOfThreads={threads}"
        runs[label] = (matrix_text(transform), f"{metric:.17g}", values)
        print(f"{label}: {seconds:.1f} s, metric {metric:.17g}\n  {matrix_text(transform)}")
    reference_label, reference = next(iter(runs.items()))
    for label, run in runs.items():
        check.check(run[0] == reference[0], f"{label}: transform differs from {reference_label}")
        check.check(run[1] == reference[1], f"{label}: metric differs from {reference_label}")
        check.check(np.array_equal(run[2], reference[2]),
                    f"{label}: resampled output differs from {reference_label}")

# Deterministic off: the metric is threaded and ITK sums the threads' derivatives in the
# order they finish, so only a tolerance holds: about 1e-3 mm is seen (the optimizer's
# step-halving decisions amplify last-digit differences, bounded by the last step length);
# 0.05 mm is asserted, over the fixed image's corners (the farthest points).
from infofusion_registration import apply  # noqa: E402

corners = t1.corners()
threaded = [register(MultimodalRegistration, t1_reader, moving, TransformType=kind,
                     NumberOfThreads=2, Deterministic=0, RandomSeed=5, **SETTINGS)[2]
            for kind in ("Rigid", "Rigid", "Affine", "Affine")]
for first, second, kind in ((threaded[0], threaded[1], "Rigid"), (threaded[2], threaded[3], "Affine")):
    spread = np.linalg.norm(apply(first, corners) - apply(second, corners), axis=1).max()
    print(f"{kind}, Deterministic=0, two runs with 2 threads: corners differ by {spread:.3g} mm")
    check.check(spread < 0.05, f"{kind}, Deterministic=0: runs differ by {spread:.3g} mm >= 0.05")

# Progress per iteration, then an abort once the progress passes 30 %.
registration = MultimodalRegistration(FixedImage=t1_reader, MovingImage=moving, **SETTINGS)
algorithm = registration.GetClientSideObject()
progress = []
abort_at = [None]


texts = set()


def on_progress(caller, event):
    value = caller.GetProgress()
    progress.append(value)
    texts.add(caller.GetProgressText() or "")
    if abort_at[0] is not None and value > abort_at[0]:
        caller.SetAbortExecute(1)


tag = algorithm.AddObserver("ProgressEvent", on_progress)
registration.UpdatePipeline()
steps = len(progress)
print(f"progress events in a full run: {steps}")
check.check(steps > 3 * 5, f"only {steps} progress events (expected one per iteration)")
check.check(all(b >= a for a, b in zip(progress, progress[1:])), "progress is not monotonic")
# The progress text names the stage (ParaView shows it beside the bar).
print(f"{len(texts)} progress texts, e.g. {sorted(texts)[:2]} ... {sorted(texts)[-1:]}")
for text in ("Registration: orientation search, first round, candidate 25 of 25",
             "Registration: orientation search, second round", "Registration, level 3 of 3"):
    check.check(any(t.startswith(text) for t in texts), f"no progress text {text!r}")

progress.clear()
abort_at[0] = 0.3
registration.RandomSeed = 7  # a new request, so the pipeline re-executes
with MessageCapture() as capture:
    start = time.perf_counter()
    registration.UpdatePipeline()
    aborted_seconds = time.perf_counter() - start
print(f"aborted run: {len(progress)} progress events, {aborted_seconds:.1f} s; "
      f"messages: {capture.output.strip()[:200]!r}")
check.check(len(progress) < steps, "the abort did not shorten the run")

# The orientation search reports progress too (it takes the first 30 %), and an abort
# there keeps the initialization's transform, with the warning.
search_share = 0.3 * 0.95
check.check(any(0.0 < p < search_share for p in progress), "no progress during the orientation search")
progress.clear()
abort_at[0] = 0.05
algorithm.SetAbortExecute(0)  # still set by the abort above
registration.RandomSeed = 8
with MessageCapture() as capture:
    registration.UpdatePipeline()
from infofusion_testing import fetch_image  # noqa: E402

output = fetch_image(registration)
stop = output.GetFieldData().GetAbstractArray("StopCondition").GetValue(0)
inside = [p for p in progress if 0.0 < p < 1.0]  # the filter's own, not the 0 and 1 around it
print(f"aborted in the search: {len(progress)} progress events, the last before 1 at "
      f"{max(inside, default=0):.3f}; stop {stop!r}")
check.check(inside and max(inside) < search_share, "the abort in the search did not stop it there")
check.check(stop == "aborted during the orientation search", f"StopCondition after an abort in the search: {stop!r}")
check.check("Registration aborted" in capture.output, "no warning after an abort in the search")
algorithm.RemoveObserver(tag)
algorithm.SetAbortExecute(0)
check.close()

"""Bad inputs give a clear error message and no crash (issue 2's list)."""
import gzip
import os

import numpy as np

from infofusion_testing import (Checker, MessageCapture, expect_error, fetch_image, image_source,
                                load_plugin, parse_args)

args = parse_args()
simple = load_plugin(args, globals())
check = Checker()

rng = np.random.default_rng(1)
dims = (12, 10, 8)
good_a = image_source(rng.normal(size=dims[::-1]).astype(np.float32), dims, name="a")
good_b = image_source(rng.normal(size=dims[::-1]).astype(np.float32), dims, name="b")


for filter_name in ("InformationFusion", "InformationMeasures"):
    make = globals()[filter_name]
    expect_error(check, lambda: make(InputA=good_a), "has 0 connections", f"{filter_name}, input B missing")
    expect_error(check, lambda: make(InputA=good_a, InputB=good_b, Bins=1), "from 2 to 4096",
                 f"{filter_name}, Bins = 1")
    expect_error(check, lambda: make(InputA=good_a, InputB=good_b, Bins=5000), "from 2 to 4096",
                 f"{filter_name}, Bins = 5000")
    vector = image_source(rng.normal(size=(np.prod(dims), 3)), dims, name="vec", components=3)
    expect_error(check, lambda: make(InputA=vector, InputB=good_b), "components", f"{filter_name}, 3-component A")
    empty = image_source(None, (0, 0, 0))
    expect_error(check, lambda: make(InputA=good_a, InputB=empty), "empty image", f"{filter_name}, empty B")
    nan = image_source(np.full(dims[::-1], np.nan, dtype=np.float32), dims, name="nan")
    expect_error(check, lambda: make(InputA=nan, InputB=good_b), "Input A ('nan'): InfoFusion: the model has no valid voxel",
                 f"{filter_name}, all-NaN A (the message names the model)")
    far = image_source(rng.normal(size=dims[::-1]).astype(np.float32), dims, origin=(1000, 0, 0), name="far")
    expect_error(check, lambda: make(InputA=good_a, InputB=far), "do not overlap", f"{filter_name}, non-overlapping grids")
    constant = image_source(np.full(dims[::-1], 3.0, dtype=np.float32), dims, name="constant")
    points = expect_error(check, lambda: make(InputA=constant, InputB=good_b), "constant",
                          f"{filter_name}, constant A (a warning; the output is still defined)", kind="WARNING")
    check.check(points == np.prod(dims), f"{filter_name}, constant A: the output is produced")

# AUTO (the default) and the automatic foreground on degenerate pairs: a warning or a
# defined output, never a crash.
def field_string(image, name):
    array = image.GetFieldData().GetAbstractArray(name)
    return array.GetValue(0) if array is not None else ""


constant = image_source(np.full(dims[::-1], 3.0, dtype=np.float32), dims, name="constant")
auto = InformationFusion(InputA=constant, InputB=good_b, Strategy="AUTO")  # noqa: F821
with MessageCapture() as capture:
    out = fetch_image(auto)
check.check("constant" in capture.output, "AUTO, constant A: the constant-model warning is given")
check.check(out.GetNumberOfPoints() == np.prod(dims) and "AUTO:" in field_string(out, "AutoRule"),
            "AUTO, constant A: a defined output with its AutoRule")

# Noise only (nothing darker on the faces than inside): no background level is found, every
# voxel is foreground and ForegroundRule says why.
noise = np.abs(rng.normal(size=dims[::-1]) + 1j * rng.normal(size=dims[::-1])).astype(np.float32)
noise_a = image_source(noise, dims, name="noise_a")
noise_b = image_source(noise[::-1].copy(), dims, name="noise_b")
out = fetch_image(InformationFusion(InputA=noise_a, InputB=noise_b))  # noqa: F821
rule = field_string(out, "ForegroundRule")
check.check("no background" in rule and out.GetFieldData().GetArray("ForegroundFraction").GetValue(0) == 1.0,
            f"all-background (noise only) pair: no background, every voxel counted ({rule!r})")

# A's head lies outside B's extent, B's inside A's grid where A is background: the
# foreground inside the overlap is B's head alone, where A is constant. The filter says so
# and the output is defined.
big = (24, 10, 8)
head = np.zeros(big[::-1], np.float32)
head[2:6, 3:7, 1:5] = 100.0 + rng.normal(size=(4, 4, 4))
left = image_source(head, big, name="left")
inside = np.zeros(dims[::-1], np.float32)
inside[2:6, 3:7, 4:8] = 50.0 + rng.normal(size=(4, 4, 4))
right = image_source(inside, dims, origin=(12, 0, 0), name="right")
points = expect_error(check, lambda: InformationFusion(InputA=left, InputB=right), "foreground voxels inside the overlap",  # noqa: F821
                      "no foreground overlap (a warning; the output is still defined)", kind="WARNING")
check.check(points == np.prod(big), "no foreground overlap: the output is produced")

# A threshold set while the automatic threshold is on is reported, not silently ignored.
points = expect_error(check, lambda: InformationFusion(InputA=good_a, InputB=good_b, Strategy="MILTT",  # noqa: F821
                                                AutomaticThreshold=1, Threshold=2.5),
                      "Threshold = 2.5 is not used", "Threshold set under AutomaticThreshold (a warning)",
                      kind="WARNING")
check.check(points == np.prod(dims), "Threshold under AutomaticThreshold: the output is produced")
with MessageCapture() as capture:
    fetch_image(InformationFusion(InputA=good_a, InputB=good_b, Strategy="MILTT", AutomaticThreshold=0,  # noqa: F821
                                  Threshold=2.5))
check.check("is not used" not in capture.output, "Threshold with AutomaticThreshold off: no warning")

# An unknown strategy: the enumeration domain refuses it in pvpython ...
expect_error(check, lambda: InformationFusion(InputA=good_a, InputB=good_b, Strategy="MAXENT"),  # noqa: F821
             "MAXENT", "unknown strategy string")
# (SetStrategyName on the VTK class is covered by the C++ test TestFusionFilters.)

# Files: missing, and a .nii.gz cut after 5000 bytes.
missing = os.path.join(args.output, "does_not_exist.nii.gz")


def open_missing():
    reader = simple.OpenDataFile(missing)
    if reader is None:
        raise RuntimeError(f"OpenDataFile could not open {missing}")
    return reader


expect_error(check, open_missing, "does_not_exist", "missing file")
if check.has_data(args, "truncated .nii.gz", "stroke_T1.nii.gz"):
    truncated = os.path.join(args.output, "cut5000.nii.gz")  # the name must not contain the expected word
    with open(os.path.join(args.data, "stroke_T1.nii.gz"), "rb") as f:
        head = f.read(5000)
    with open(truncated, "wb") as f:
        f.write(head)
    expect_error(check, lambda: simple.OpenDataFile(truncated), "truncated", "truncated .nii.gz")

check.close()

"""B on another grid is resampled onto A's (trilinear, honouring spacing, origin and
direction) and the output says so; identical grids are not resampled."""
import os

import numpy as np

from infofusion_testing import (Checker, fetch_image, field_value, image_source, load_plugin,
                                parse_args, point_array)

args = parse_args()
simple = load_plugin(args, globals())
check = Checker()


def grid_points(dims, spacing, origin, direction):
    k, j, i = np.meshgrid(np.arange(dims[2]), np.arange(dims[1]), np.arange(dims[0]), indexing="ij")
    index = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1) * np.asarray(spacing)
    return np.asarray(origin) + index @ np.asarray(direction).reshape(3, 3).T


def linear(points):
    return 3.0 + 0.5 * points[:, 0] - 0.25 * points[:, 1] + 0.125 * points[:, 2]


# A: 20x18x16 at 1 mm. B: a linear field sampled on a coarser, rotated, shifted grid.
dims_a, spacing_a, origin_a, dir_a = (20, 18, 16), (1.0, 1.0, 1.0), (0.0, 0.0, 0.0), np.eye(3)
rot = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # 90 degrees about z
# B covers x in [-4, 15.5] only (index j runs along -x): A overlaps it in part.
dims_b, spacing_b, origin_b = (12, 14, 10), (2.0, 1.5, 2.0), (15.5, -0.7, -1.0)
values_a = linear(grid_points(dims_a, spacing_a, origin_a, dir_a)) ** 2
values_b = linear(grid_points(dims_b, spacing_b, origin_b, rot))
a = image_source(values_a.astype(np.float64), dims_a, spacing_a, origin_a, name="a", direction=dir_a)
b = image_source(values_b.astype(np.float64), dims_b, spacing_b, origin_b, name="b", direction=rot)
for filter_name in ("InformationFusion", "InformationMeasures"):
    out = fetch_image(globals()[filter_name](InputA=a, InputB=b, Bins=16))
    check.check(out.GetDimensions() == dims_a, f"{filter_name}: output on A's grid")
    check.check(field_value(out, "ResampledB") == 1.0, f"{filter_name}: field data says B was resampled")
    got = point_array(out, "b").astype(np.float64)
    want = linear(grid_points(dims_a, spacing_a, origin_a, dir_a))
    inside = np.isfinite(got)
    overlap = field_value(out, "OverlapFraction")
    check.check(0.2 < overlap < 1.0 and abs(overlap - inside.mean()) < 1e-12,
                f"{filter_name}: partial overlap {overlap:.3f} equals the finite fraction")
    err = np.max(np.abs(got[inside] - want[inside]))
    check.check(err < 1e-4, f"{filter_name}: trilinear resampling of a linear field is exact (err {err:.2e})")

# Identical grids: no resampling, B's own values.
same = image_source((np.sqrt(values_a) + 1.0).astype(np.float32), dims_a, spacing_a, origin_a, name="same")
out = fetch_image(InformationFusion(InputA=a, InputB=same))  # noqa: F821
check.check(field_value(out, "ResampledB") == 0.0, "identical grids are not resampled")
check.check(field_value(out, "OverlapFraction") == 1.0, "identical grids overlap fully")

# Real data: spm_SPECT is stored x-mirrored against spm_avg152T1 (same space).
if not check.has_data(args, "the mirrored SPECT", "spm_avg152T1.nii.gz", "spm_SPECT.nii.gz"):
    check.close()
t1 = simple.OpenDataFile(os.path.join(args.data, "spm_avg152T1.nii.gz"))
spect = simple.OpenDataFile(os.path.join(args.data, "spm_SPECT.nii.gz"))
out = fetch_image(InformationFusion(InputA=t1, InputB=spect))  # noqa: F821
raw = fetch_image(spect)
raw_values = point_array(raw, "spm_SPECT").astype(np.float64).reshape(raw.GetDimensions()[::-1])
got = point_array(out, "spm_SPECT").astype(np.float64).reshape(out.GetDimensions()[::-1])
check.check(field_value(out, "ResampledB") == 1.0, "spm_SPECT (mirrored direction) is resampled")
flip_err = np.nanmax(np.abs(got - raw_values[:, :, ::-1])) if got.shape == raw_values.shape else np.inf
direct_err = np.nanmax(np.abs(got - raw_values)) if got.shape == raw_values.shape else np.inf
print(f"SPECT on T1's grid: max |resampled - mirrored raw| = {flip_err:.3g}, "
      f"max |resampled - raw| = {direct_err:.3g}")
check.check(flip_err < 1e-3 * max(1.0, np.nanmax(np.abs(raw_values))),
            "SPECT resampled onto T1's grid is the raw array mirrored in x")

check.close()

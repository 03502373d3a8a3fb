"""Independent cross-check: numpy recomputes CE, MI, the specific informations I2 and I3
(SPEC 11), ER and EE from the raw arrays of the stroke pair (T1 = A, FLAIR = B) and
compares with InformationMeasures."""
import os
import time

import numpy as np

import infofusion_rules as rules
from infofusion_testing import (Checker, fetch_image, field_value, load_plugin, parse_args,
                                point_array, require_data)

args = parse_args()
require_data(args, "stroke_T1.nii.gz", "stroke_FLAIR.nii.gz")
simple = load_plugin(args, globals())
check = Checker()
BINS = 256

t1 = simple.OpenDataFile(os.path.join(args.data, "stroke_T1.nii.gz"))
flair = simple.OpenDataFile(os.path.join(args.data, "stroke_FLAIR.nii.gz"))
# SPEC 3-4 over every voxel (the foreground has its own numpy test, Python.AutoNumpy).
measures = InformationMeasures(InputA=t1, InputB=flair, Bins=BINS, HigherOrder=1, Foreground='All')  # noqa: F821
start = time.perf_counter()
out = fetch_image(measures)
print(f"InformationMeasures (CE, MI, I2, I3, ER, EE at {BINS} bins): {time.perf_counter() - start:.2f} s "
      "including reading")
dims = out.GetDimensions()

a = point_array(out, "stroke_T1")
b = point_array(out, "stroke_FLAIR")
start = time.perf_counter()
qa = rules.quantize(a, BINS)
qb = rules.quantize(b, BINS)
maps, globals_ = rules.channel_maps(qa, qb, BINS)
er_a, ee_a = rules.higher_order_maps(qa, dims, BINS)
er_b, ee_b = rules.higher_order_maps(qb, dims, BINS)
print(f"numpy reference: {time.perf_counter() - start:.2f} s")
maps.update({"ER_A": er_a, "EE_A": ee_a, "ER_B": er_b, "EE_B": ee_b})

for name, want in maps.items():
    got = point_array(out, name).astype(np.float64)
    same_nan = np.array_equal(np.isnan(got), np.isnan(want))
    check.check(same_nan, f"{name}: NaN pattern matches numpy")
    ok = ~np.isnan(want)
    # float32 maps: relative 1e-6 of the value plus a small absolute floor
    err = np.max(np.abs(got[ok] - want[ok]) / (1e-6 + np.abs(want[ok])))
    check.check(err < 1e-5, f"{name}: matches numpy (max relative error {err:.2e})")
    check.check(np.nanmax(want) > np.nanmin(want), f"{name}: the map is not constant")

# SPEC 11: each specific information averages to I(A;B) (sum_x p(x) I_k(x), here the voxel
# mean: every voxel of the pair is valid in both), and I2 can be negative.
for name in ("MI_A", "MI_B", "I2_A", "I2_B", "I3_A", "I3_B"):
    got = point_array(out, name).astype(np.float64)
    mean = float(np.mean(got[~np.isnan(got)]))
    check.check(abs(mean - globals_["MI_AB"]) < 1e-5,
                f"{name}: voxel mean {mean:.9f} = I(A;B) {globals_['MI_AB']:.9f}")
    want_mean = float(np.nanmean(maps[name]))
    check.check(abs(want_mean - globals_["MI_AB"]) < 1e-9, f"{name}: numpy's mean is I(A;B) to 1e-9")
i2_min = float(np.nanmin(point_array(out, "I2_A")))
check.check(i2_min < 0, f"I2_A is negative somewhere (min {i2_min:.4f})")

for name, want in globals_.items():
    got = field_value(out, name)
    check.check(abs(got - want) < 1e-9, f"{name}: {got:.12f} vs numpy {want:.12f}")

check.close()

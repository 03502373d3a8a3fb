"""Independent cross-check: numpy recomputes CE, MI, ER and EE from the raw arrays
of the stroke pair (T1 = A, FLAIR = B) and compares with InformationMeasures."""
import os
import time

import numpy as np

import infofusion_rules as rules
from infofusion_testing import Checker, fetch_image, field_value, load_plugin, parse_args, point_array

args = parse_args()
simple = load_plugin(args, globals())
check = Checker()
BINS = 256

t1 = simple.OpenDataFile(os.path.join(args.data, "stroke_T1.nii.gz"))
flair = simple.OpenDataFile(os.path.join(args.data, "stroke_FLAIR.nii.gz"))
measures = InformationMeasures(InputA=t1, InputB=flair, Bins=BINS, HigherOrder=1)  # noqa: F821
start = time.perf_counter()
out = fetch_image(measures)
print(f"InformationMeasures (CE, MI, ER, EE at {BINS} bins): {time.perf_counter() - start:.2f} s "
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

for name, want in globals_.items():
    got = field_value(out, name)
    check.check(abs(got - want) < 1e-9, f"{name}: {got:.12f} vs numpy {want:.12f}")

check.close()

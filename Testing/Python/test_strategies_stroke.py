"""All 20 rule strategies (SPEC 6's 16 and SPEC 11's MI2 NMI2 MI3 NMI3; AUTO is tested
apart) on the stroke pair (T1 = A, FLAIR = B) through pvpython.

For each strategy: Source must equal the rule recomputed in numpy from the filter's
own measure maps (raw maps for M*/asymmetric, the *_Normalized maps for NM*), the
normalized maps must equal an independent numpy normalization with collapse, and
Fused must be the chosen model's intensity normalized over its range. For the specific
informations the raw maps must also equal numpy's I2/I3 (SPEC 11) recomputed from the
intensities, and the Source of MI2 and MI3 the rule applied to numpy's own maps.
"""
import os

import numpy as np

import infofusion_rules as rules
from infofusion_testing import (Checker, fetch_image, field_value, load_plugin, parse_args,
                                point_array, require_data)

args = parse_args()
require_data(args, "stroke_T1.nii.gz", "stroke_FLAIR.nii.gz")
simple = load_plugin(args, globals())
check = Checker()

t1 = simple.OpenDataFile(os.path.join(args.data, "stroke_T1.nii.gz"))
flair = simple.OpenDataFile(os.path.join(args.data, "stroke_FLAIR.nii.gz"))
# SPEC 6 over every voxel, as the thesis (the foreground has its own test, Python.AutoNumpy).
fusion = InformationFusion(InputA=t1, InputB=flair, Bins=256, AutomaticThreshold=0, Foreground="All",  # noqa: F821
                           OutputMeasureMaps="All")

collapse = {"CollapseMinA": 10.0, "CollapseMaxA": 5.0, "CollapseMinB": 2.0, "CollapseMaxB": 20.0}
oracle = None  # numpy's channel maps, made at the first specific-information strategy
for strategy in rules.STRATEGIES:
    measure = rules.measure_of(strategy)
    fusion.Strategy = strategy
    normalized = strategy.startswith("NM")
    for key, value in collapse.items():
        setattr(fusion, key, value if normalized else 0.0)
    reference = "B" if strategy.endswith("LTT") else "A"
    fusion.ReferenceModel = reference
    if rules.is_asymmetric(strategy):
        # T = the reference map's mean: both branches must then occur.
        fusion.Threshold = 0.0
        raw = point_array(fetch_image(fusion), f"{measure}_{reference}")
        fusion.Threshold = float(np.nanmean(raw))
    out = fetch_image(fusion)
    check.check(out.GetFieldData().GetAbstractArray("Strategy").GetValue(0) == strategy,
                f"{strategy}: field data names the strategy")
    source = point_array(out, "Source")
    a = point_array(out, "stroke_T1").astype(np.float64)
    b = point_array(out, "stroke_FLAIR").astype(np.float64)
    ma_raw = point_array(out, f"{measure}_A").astype(np.float64)
    mb_raw = point_array(out, f"{measure}_B").astype(np.float64)
    ma_norm = point_array(out, f"{measure}_A_Normalized").astype(np.float64)
    mb_norm = point_array(out, f"{measure}_B_Normalized").astype(np.float64)

    cmin_a, cmax_a = fusion.CollapseMinA, fusion.CollapseMaxA
    cmin_b, cmax_b = fusion.CollapseMinB, fusion.CollapseMaxB
    expect_na = rules.normalize_collapse(ma_raw, cmin_a, cmax_a)
    expect_nb = rules.normalize_collapse(mb_raw, cmin_b, cmax_b)
    for name, got, want in (("A", ma_norm, expect_na), ("B", mb_norm, expect_nb)):
        same_nan = np.array_equal(np.isnan(got), np.isnan(want))
        err = np.nanmax(np.abs(got - want)) if same_nan else np.inf
        check.check(same_nan and err < 1e-6, f"{strategy}: {measure}_{name}_Normalized matches numpy (max err {err})")

    if measure in ("I2", "I3"):
        if oracle is None:
            qa, qb = rules.quantize(a, 256), rules.quantize(b, 256)
            oracle, _ = rules.channel_maps(qa, qb, 256)
        for name, got in ((f"{measure}_A", ma_raw), (f"{measure}_B", mb_raw)):
            want = oracle[name]
            same_nan = np.array_equal(np.isnan(got), np.isnan(want))
            ok = ~np.isnan(want)
            err = np.max(np.abs(got[ok] - want[ok]) / (1e-6 + np.abs(want[ok]))) if same_nan else np.inf
            check.check(same_nan and err < 1e-5, f"{strategy}: {name} matches numpy (max relative error {err:.2e})")
        if not normalized:
            # The whole decision in numpy: its maps stored as float32 (as the filter's), the rule.
            na32 = oracle[f"{measure}_A"].astype(np.float32).astype(np.float64)
            nb32 = oracle[f"{measure}_B"].astype(np.float32).astype(np.float64)
            valid = np.ones(a.shape, dtype=bool)
            numpy_source = rules.decide(strategy, na32, nb32, valid, valid)
            differ = int(np.count_nonzero(numpy_source != point_array(out, "Source")))
            check.check(differ == 0, f"{strategy}: Source equals numpy's from numpy's maps ({differ} voxels differ)")

    ma = ma_norm if normalized else ma_raw
    mb = mb_norm if normalized else mb_raw
    valid = np.ones(a.shape, dtype=bool)
    want_source = rules.decide(strategy, ma, mb, valid, valid, reference, fusion.Threshold)
    mismatches = int(np.count_nonzero(want_source != source))
    check.check(mismatches == 0, f"{strategy}: Source matches the rule ({mismatches} voxels differ)")
    fraction_b = float(np.mean(source))
    check.check(0.0 < fraction_b < 1.0, f"{strategy}: both models are chosen somewhere (B fraction {fraction_b:.3f})")

    norm_a = (a - a.min()) / (a.max() - a.min())
    norm_b = (b - b.min()) / (b.max() - b.min())
    want_fused = np.where(source == 0, norm_a, norm_b)
    fused = point_array(out, "Fused").astype(np.float64)
    err = np.max(np.abs(fused - want_fused))
    check.check(err < 1e-6, f"{strategy}: Fused is the chosen model normalized (max err {err:.2e})")
    rg = point_array(out, "FusedRedGreen")
    check.check(np.all(rg[source == 0, 1] == 0) and np.all(rg[source == 1, 0] == 0),
                f"{strategy}: FusedRedGreen is red where A, green where B")
    print(f"{strategy:6s} B fraction {fraction_b:.3f}  T={fusion.Threshold:.3f}  cache hit "
          f"{int(field_value(out, 'MeasureCacheHit'))}")

# The automatic threshold is the reference's global measure: for CE and MI that is the
# voxel mean of the reference map (SPEC 3's identities), within float rounding.
fusion.AutomaticThreshold = 1
for strategy, reference in (("CELTT", "A"), ("CEMTT", "B"), ("MILTT", "A"), ("MIMTT", "B")):
    fusion.Strategy = strategy
    fusion.ReferenceModel = reference
    out = fetch_image(fusion)
    used = field_value(out, "ThresholdUsed")
    measure = rules.measure_of(strategy)
    mean = float(np.mean(point_array(out, f"{measure}_{reference}").astype(np.float64)))
    global_name = {"CE": "H_B_given_A" if reference == "A" else "H_A_given_B", "MI": "MI_AB"}[measure]
    check.check(used == field_value(out, global_name), f"{strategy}/{reference}: T = {global_name} = {used:.6f}")
    check.check(abs(used - mean) < 1e-5, f"{strategy}/{reference}: T equals the mean of the map ({mean:.6f})")
    ma = point_array(out, f"{measure}_A").astype(np.float64)
    mb = point_array(out, f"{measure}_B").astype(np.float64)
    valid = np.ones(ma.shape, dtype=bool)
    want = rules.decide(strategy, ma, mb, valid, valid, reference, used)
    check.check(np.array_equal(want, point_array(out, "Source")), f"{strategy}/{reference}: Source follows T")

check.close()

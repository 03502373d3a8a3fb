"""SPEC 11's foreground and the AUTO strategy against their numpy re-implementation
(infofusion_auto.py, written from Filters/Core/Foreground.h and Filters/Core/AutoFusion.h).

On the default MultimodalHeadPhantom (A = CT, port 0; B = MR-T1, port 1), on the phantom
with twice the noise (where AUTO's merge and restart runs), and on the stroke pair (A = T1,
B = FLAIR):
  (a) the filter's foreground (a voxel valid in both models is foreground exactly where its
      MI_A is finite) equals infofusion_auto.foreground(A, B), ForegroundFraction is its
      mean, background voxels have Source = A and Fused = A normalized over A's foreground
      range, clamped to [0, 1];
  (b) with Strategy AUTO, Source equals numpy's (SPEC 2 quantization over each model's
      foreground voxels, the joint histogram, fit_auto_rule, auto_source) voxel for voxel,
      and the AutoRule string's figures agree with numpy's to the 4 significant digits it
      prints (the share from B is also compared, to 1e-6, as the filter's Source gives it);
      with OutputSegmentation, Class equals numpy's class + 1 and Foreground numpy's mask;
  (c) Source, Fused and AutoRule are bit-identical for NumberOfThreads 1, 2 and 3;
  (d) Foreground = 'All' gives ForegroundFraction = OverlapFraction, and the thesis's
      results: MI_A, MI_B and MMI's Source as numpy computes them over every voxel, and AUTO
      fitted to the whole joint histogram.
  (e) SPEC 11's four background cases on small synthetic pairs: a zero background around a
      box; CT air (-1000 + Gaussian noise) around a sphere; Rician MR noise around a
      sphere; an enclosed air cavity (at the background level in both models) that must
      stay foreground. The filter's foreground equals numpy's and the true geometry.

Without ../shared/data the stroke pair is skipped (said so in the output); the rest runs.
"""
import math
import os
import re

import numpy as np

import infofusion_auto as auto
import infofusion_rules as rules
from infofusion_testing import (Checker, fetch_image, field_value, image_source, load_plugin,
                                parse_args, point_array)

args = parse_args()
simple = load_plugin(args, globals())
check = Checker()
BINS = 256
INVALID = 0xFFFF


def shape_of(image):
    nx, ny, nz = image.GetDimensions()
    return (nz, ny, nx)


def field_string(image, name):
    array = image.GetFieldData().GetAbstractArray(name)
    return None if array is None else array.GetValue(0)


def models(image):
    """A's and B's arrays of a fusion output, float64 (B is on A's grid)."""
    name_a, name_b = field_string(image, "ArrayA"), field_string(image, "ArrayB")
    return (point_array(image, name_a).astype(np.float64),
            point_array(image, name_b).astype(np.float64))


def numpy_foreground(image):
    a, b = models(image)
    shape = shape_of(image)
    return auto.foreground(a.reshape(shape), b.reshape(shape)).reshape(-1).astype(bool)


def filter_foreground(image):
    """Where both models are valid: foreground exactly where MI_A is finite."""
    a, b = models(image)
    both = np.isfinite(a) & np.isfinite(b)
    return np.isfinite(point_array(image, "MI_A")), both


def numpy_auto(a, b, valid, bins=BINS, with_class=False):
    """(Source, rule, share from B[, Class]) of AUTO in numpy; `valid` restricts both models."""
    qa = rules.quantize(a, bins, valid & np.isfinite(a))
    qb = rules.quantize(b, bins, valid & np.isfinite(b))
    both = (qa >= 0) & (qb >= 0)
    joint = np.bincount(qa[both] * bins + qb[both], minlength=bins * bins).reshape(bins, bins)
    rule = auto.fit_auto_rule(joint)
    bins_a, bins_b = np.where(qa >= 0, qa, INVALID), np.where(qb >= 0, qb, INVALID)
    source = auto.auto_source(bins_a, bins_b, rule)
    share_b = float(np.mean(source[both]))
    if with_class:
        return source, rule, share_b, auto.auto_class(bins_a, bins_b, rule)
    return source, rule, share_b


NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def parse_auto_rule(text):
    """The figures of AutoFusionRule::describe(): sd A, sd B, % from B, and per class
    (share %, mean bin A, mean bin B, overlap A, overlap B, model)."""
    sd = re.search(rf"\(sd ({NUMBER}) bins of A, ({NUMBER}) bins of B\)", text)
    from_b = re.search(rf"; ({NUMBER})% of the foreground from B", text)
    tail = text.split("model):", 1)[1] if "model):" in text else ""
    classes = []
    for part in tail.split(";"):
        m = re.match(rf"\s*({NUMBER})%, ({NUMBER}), ({NUMBER}), ({NUMBER}), ({NUMBER}) -> ([AB])\s*$", part)
        if m:
            classes.append(tuple(float(m.group(k)) for k in range(1, 6)) + (m.group(6),))
    return {"sd": None if sd is None else (float(sd.group(1)), float(sd.group(2))),
            "from_b": None if from_b is None else float(from_b.group(1)), "classes": classes}


def agrees_to_digits(printed, exact, digits=4):
    """`printed` is `exact` written with `digits` significant digits (C++ precision 4)."""
    if exact == 0.0:
        return printed == 0.0
    scale = max(abs(exact), abs(printed))
    unit = 10.0 ** (math.floor(math.log10(scale)) - (digits - 1))
    return abs(printed - exact) <= 0.5 * unit * (1.0 + 1e-9) + 1e-300


def check_auto_rule_string(label, text, rule, share_b):
    parsed = parse_auto_rule(text)
    check.check(parsed["sd"] is not None and parsed["from_b"] is not None,
                f"{label}: AutoRule has the sd and the share from B: {text[:160]}")
    if parsed["sd"] is None or parsed["from_b"] is None:
        return
    k = len(rule["share"])
    check.check(len(parsed["classes"]) == k, f"{label}: AutoRule lists {len(parsed['classes'])} classes, numpy {k}")
    check.check(agrees_to_digits(parsed["sd"][0], math.sqrt(rule["var_a"]))
                and agrees_to_digits(parsed["sd"][1], math.sqrt(rule["var_b"])),
                f"{label}: AutoRule's sd {parsed['sd']} vs numpy ({math.sqrt(rule['var_a']):.6g}, "
                f"{math.sqrt(rule['var_b']):.6g})")
    check.check(agrees_to_digits(parsed["from_b"], 100.0 * share_b),
                f"{label}: AutoRule's {parsed['from_b']}% from B vs numpy {100.0 * share_b:.6f}%")
    worst = []
    for c, got in enumerate(parsed["classes"][:k]):
        want = (100.0 * rule["share"][c], rule["mean_a"][c], rule["mean_b"][c],
                rule["confusion"][c, 0], rule["confusion"][c, 1], "B" if rule["shows"][c] else "A")
        ok = all(agrees_to_digits(g, w) for g, w in zip(got[:5], want[:5])) and got[5] == want[5]
        if not ok:
            worst.append(f"class {c}: filter {got}, numpy {tuple(float(f'{w:.6g}') for w in want[:5]) + want[5:]}")
    check.check(not worst, f"{label}: AutoRule's classes agree with numpy to 4 digits: {'; '.join(worst)}")
    return parsed


def check_pair(label, a_port, b_port):
    print(f"--- {label}")
    # (a) the foreground, from MMI's maps.
    fusion = InformationFusion(InputA=a_port, InputB=b_port, Strategy="MMI")  # noqa: F821
    check.check(fusion.Foreground == "Automatic", f"{label}: Foreground defaults to Automatic ({fusion.Foreground})")
    out = fetch_image(fusion)
    a, b = models(out)
    n = a.size
    want_fg = numpy_foreground(out)
    got_fg, both = filter_foreground(out)
    differ = int(np.count_nonzero(want_fg[both] != got_fg[both]))
    check.check(differ == 0, f"{label}: the foreground equals numpy's where both models are valid "
                             f"({differ} of {int(both.sum())} voxels differ)")
    fraction = field_value(out, "ForegroundFraction")
    count = int(want_fg.sum())
    check.check(round(fraction * n) == count and abs(fraction - count / n) < 1e-12,
                f"{label}: ForegroundFraction {fraction:.9f} = numpy's {count / n:.9f} ({count} of {n})")
    check.check(0.05 < count / n < 0.95, f"{label}: the foreground is neither empty nor all ({count / n:.3f})")
    print(f"{label}: foreground {count} of {n} voxels ({count / n:.4f}); {field_string(out, 'ForegroundRule')}")
    back = ~want_fg
    source = point_array(out, "Source")
    check.check(np.all(source[back] == 0), f"{label}: background voxels have Source = A")
    fa = want_fg & np.isfinite(a)
    lo, hi = a[fa].min(), a[fa].max()
    want_fused_back = np.clip((a[back] - lo) / (hi - lo), 0.0, 1.0)
    fused = point_array(out, "Fused").astype(np.float64)
    err = float(np.max(np.abs(fused[back] - want_fused_back))) if back.any() else 0.0
    check.check(err < 1e-6, f"{label}: background Fused = A normalized over A's foreground range, "
                            f"clamped (max err {err:.2e})")
    simple.Delete(fusion)

    # (b) AUTO against numpy, with the segmentation outputs.
    fusion = InformationFusion(InputA=a_port, InputB=b_port)  # noqa: F821
    check.check(fusion.Strategy == "AUTO", f"{label}: the default strategy is AUTO ({fusion.Strategy})")
    fusion.OutputSegmentation = 1
    out = fetch_image(fusion)
    source = point_array(out, "Source")
    want_source, rule, share_b, want_class = numpy_auto(a, b, want_fg, with_class=True)
    differ = int(np.count_nonzero(want_source != source))
    check.check(differ == 0, f"{label}: AUTO's Source equals numpy's ({differ} voxels differ)")
    got_class = point_array(out, "Class")
    differ = int(np.count_nonzero(want_class != got_class))
    check.check(differ == 0, f"{label}: the Class array equals numpy's class + 1 where both models are "
                             f"valid, 0 elsewhere ({differ} voxels differ; classes 1..{int(got_class.max())})")
    got_mask = point_array(out, "Foreground")
    differ = int(np.count_nonzero(got_mask.astype(bool) != want_fg))
    check.check(differ == 0, f"{label}: the Foreground array equals numpy's foreground ({differ} differ)")
    valid_fg = want_fg & np.isfinite(a) & np.isfinite(b)
    got_share = float(np.mean(source[valid_fg] == 1))
    check.check(abs(got_share - share_b) < 1e-6,
                f"{label}: AUTO's share of the foreground from B {got_share:.9f} = numpy's {share_b:.9f}")
    text = field_string(out, "AutoRule")
    check.check(text is not None and text.startswith("AUTO"), f"{label}: AutoRule is recorded")
    if text:
        check_auto_rule_string(label, text, rule, share_b)
        print(f"{label}: {text}")
    print(f"{label}: AUTO takes {100 * got_share:.2f}% of the foreground from B (numpy {100 * share_b:.2f}%)")
    fused_auto = point_array(out, "Fused").copy()
    simple.Delete(fusion)

    # (c) thread counts.
    results = {}
    for threads in (1, 2, 3):
        fusion = InformationFusion(InputA=a_port, InputB=b_port, NumberOfThreads=threads)  # noqa: F821
        out = fetch_image(fusion)
        results[threads] = (point_array(out, "Source").tobytes(), point_array(out, "Fused").tobytes(),
                            field_string(out, "AutoRule"), field_value(out, "ForegroundFraction"))
        simple.Delete(fusion)
    for threads in (2, 3):
        same = [name for name, x, y in zip(("Source", "Fused", "AutoRule", "ForegroundFraction"),
                                           results[1], results[threads]) if x == y]
        check.check(len(same) == 4, f"{label}: {threads} threads give 1 thread's outputs (identical: {same})")
    check.check(results[1][0] == source.tobytes() and results[1][1] == fused_auto.tobytes(),
                f"{label}: NumberOfThreads 1 gives the default run's Source and Fused")

    # (d) Foreground = 'All': the thesis's results.
    fusion = InformationFusion(InputA=a_port, InputB=b_port, Foreground="All", Strategy="MMI")  # noqa: F821
    out = fetch_image(fusion)
    overlap = field_value(out, "OverlapFraction")
    fraction = field_value(out, "ForegroundFraction")
    check.check(fraction == overlap, f"{label}: with Foreground All, ForegroundFraction {fraction} = "
                                     f"OverlapFraction {overlap}")
    qa, qb = rules.quantize(a, BINS), rules.quantize(b, BINS)
    maps, _ = rules.channel_maps(qa, qb, BINS)
    for name in ("MI_A", "MI_B"):
        got = point_array(out, name).astype(np.float64)
        want = maps[name]
        same_nan = np.array_equal(np.isnan(got), np.isnan(want))
        ok = ~np.isnan(want)
        err = float(np.max(np.abs(got[ok] - want[ok]) / (1e-6 + np.abs(want[ok])))) if same_nan else np.inf
        check.check(same_nan and err < 1e-5, f"{label}: All: {name} matches numpy over every voxel "
                                             f"(max relative error {err:.2e})")
    valid_a, valid_b = np.isfinite(a), np.isfinite(b)
    want = rules.decide("MMI", point_array(out, "MI_A").astype(np.float64),
                        point_array(out, "MI_B").astype(np.float64), valid_a, valid_b)
    differ = int(np.count_nonzero(want != point_array(out, "Source")))
    check.check(differ == 0, f"{label}: All: MMI's Source follows the rule ({differ} voxels differ)")
    fusion.Strategy = "AUTO"
    out = fetch_image(fusion)
    everything = np.ones(a.shape, bool)
    want_source, rule, share_b = numpy_auto(a, b, everything)
    source = point_array(out, "Source")
    differ = int(np.count_nonzero(want_source != source))
    check.check(differ == 0, f"{label}: All: AUTO's Source equals numpy's fitted to every voxel "
                             f"({differ} voxels differ)")
    text = field_string(out, "AutoRule")
    if text:
        check_auto_rule_string(f"{label} (All)", text, rule, share_b)
    norm_a = (a - a.min()) / (a.max() - a.min())
    norm_b = (b - b.min()) / (b.max() - b.min())
    err = float(np.max(np.abs(point_array(out, "Fused") - np.where(source == 0, norm_a, norm_b))))
    check.check(err < 1e-6, f"{label}: All: Fused is the chosen model normalized over its whole range "
                            f"(max err {err:.2e})")
    print(f"{label}: with Foreground All, AUTO takes {100 * float(np.mean(source)):.2f}% of the grid from B")
    simple.Delete(fusion)


phantom = MultimodalHeadPhantom()  # noqa: F821
check_pair("phantom CT/MR", simple.OutputPort(phantom, 0), simple.OutputPort(phantom, 1))
# Twice the noise: EM leaves two classes on the parenchyma, so the merge and restart runs.
noisy = MultimodalHeadPhantom(CTNoise=12.0, MRNoise=0.04)  # noqa: F821
check_pair("phantom CT/MR, twice the noise", simple.OutputPort(noisy, 0), simple.OutputPort(noisy, 1))

if check.has_data(args, "the stroke pair", "stroke_T1.nii.gz", "stroke_FLAIR.nii.gz"):
    check_pair("stroke T1/FLAIR", simple.OpenDataFile(os.path.join(args.data, "stroke_T1.nii.gz")),
               simple.OpenDataFile(os.path.join(args.data, "stroke_FLAIR.nii.gz")))


# (e) SPEC 11's four background cases, on small synthetic pairs (x fastest: arrays (nz, ny, nx)).
DIMS = (48, 44, 40)  # nx, ny, nz
SHAPE = (DIMS[2], DIMS[1], DIMS[0])
rng = np.random.default_rng(11)
z, y, x = np.meshgrid(*[np.arange(n, dtype=np.float64) for n in SHAPE], indexing="ij")
centre = [(n - 1) / 2.0 for n in SHAPE]
radius = np.sqrt((z - centre[0]) ** 2 + (y - centre[1]) ** 2 + (x - centre[2]) ** 2)
sphere = radius <= 15.0
skull = sphere & (radius > 12.5)
brain = radius <= 12.5
cavity = np.sqrt((z - centre[0]) ** 2 + (y - centre[1] - 4.0) ** 2 + (x - centre[2] + 3.0) ** 2) <= 4.0


def rician(signal, sigma):
    return np.hypot(signal + rng.normal(0.0, sigma, signal.shape), rng.normal(0.0, sigma, signal.shape))


def ct(air_noise=10.0):
    v = -1000.0 + rng.normal(0.0, air_noise, SHAPE)
    v[brain] = 35.0 + rng.normal(0.0, air_noise, int(brain.sum()))
    v[skull] = 900.0 + rng.normal(0.0, air_noise, int(skull.sum()))
    return v


def mr(sigma=0.02):
    signal = np.zeros(SHAPE)
    signal[brain] = 0.7 + 0.1 * (x[brain] > centre[2])  # two tissues
    signal[skull] = 0.0  # bone is dark in MR: only CT keeps it foreground
    signal[sphere & (radius > 14.0)] = 0.95  # scalp, bright in T1
    return rician(signal, sigma)


box = np.zeros(SHAPE, bool)
box[8:32, 10:34, 12:36] = True
zero_a = np.where(box, 50.0 + 40.0 * (x > centre[2]) + rng.uniform(1.0, 10.0, SHAPE), 0.0)
zero_b = np.where(box, 120.0 - 60.0 * (y > centre[1]) + rng.uniform(1.0, 10.0, SHAPE), 0.0)
ct_a, mr_b = ct(), mr()
mr_t1 = mr()
mr_t2 = rician(np.where(brain, 0.3 + 0.5 * (x > centre[2]), np.where(sphere & (radius > 14.0), 0.6, 0.0)), 0.02)
cav_a, cav_b = ct(), mr()
cav_a[cavity] = -1000.0 + rng.normal(0.0, 10.0, int(cavity.sum()))  # air, as outside
cav_b[cavity] = rician(np.zeros(int(cavity.sum())), 0.02)

CASES = [  # label, A, B, true foreground
    ("zero background, box", zero_a, zero_b, box),
    ("CT air with noise, sphere (B: Rician MR)", ct_a, mr_b, sphere),
    ("Rician MR noise, sphere (T1 / T2)", mr_t1, mr_t2, sphere),
    ("enclosed air cavity in the sphere", cav_a, cav_b, sphere),
]
for label, va, vb, truth in CASES:
    pa = image_source(va.astype(np.float32), DIMS, name="A")
    pb = image_source(vb.astype(np.float32), DIMS, name="B")
    fusion = InformationFusion(InputA=pa, InputB=pb, Strategy="MMI")  # noqa: F821
    out = fetch_image(fusion)
    want_fg = auto.foreground(va.astype(np.float32).astype(np.float64),
                              vb.astype(np.float32).astype(np.float64)).reshape(-1).astype(bool)
    got_fg, both = filter_foreground(out)
    differ = int(np.count_nonzero(want_fg != got_fg))
    check.check(both.all() and differ == 0, f"{label}: the filter's foreground equals numpy's ({differ} voxels differ)")
    fraction = field_value(out, "ForegroundFraction")
    check.check(abs(fraction - want_fg.mean()) < 1e-12, f"{label}: ForegroundFraction {fraction:.6f} = numpy's {want_fg.mean():.6f}")
    truth_flat = truth.reshape(-1)
    missed = int(np.count_nonzero(truth_flat & ~got_fg))
    check.check(missed == 0, f"{label}: every voxel of the object is foreground ({missed} are not)")
    true_back = 1.0 - truth_flat.mean()
    got_back = 1.0 - got_fg.mean()
    check.check(abs(got_back - true_back) < 0.005,
                f"{label}: background fraction {got_back:.4f} is the true {true_back:.4f} (to 0.005)")
    if label.startswith("enclosed"):
        inside = int(np.count_nonzero(got_fg[cavity.reshape(-1)]))
        check.check(inside == int(cavity.sum()),
                    f"{label}: the cavity stays foreground ({inside} of {int(cavity.sum())} voxels)")
    print(f"{label}: background {got_back:.4f} (true {true_back:.4f}); {field_string(out, 'ForegroundRule')}")
    fusion.Strategy = "AUTO"
    out = fetch_image(fusion)
    want_source, _, _ = numpy_auto(va.astype(np.float32).reshape(-1).astype(np.float64),
                                   vb.astype(np.float32).reshape(-1).astype(np.float64), want_fg)
    differ = int(np.count_nonzero(want_source != point_array(out, "Source")))
    check.check(differ == 0, f"{label}: AUTO's Source equals numpy's ({differ} voxels differ)")
    simple.Delete(fusion)

check.close()

"""The real-data table (issue 11): every strategy with the default properties otherwise
(Foreground Automatic, ReferenceModel A, AutomaticThreshold on, Bins 256) on

    stroke_T1 / stroke_FLAIR, spm_avg152T1 / spm_PET, spm_avg152T1 / spm_SPECT (SPECT is
    stored x-mirrored: B is resampled onto A's grid) and the default phantom (CT / MR-T1),
    as infofusion_pairs.py lists them.

For each pair and strategy: the share of the foreground taken from B (Source == 1 over the
foreground voxels), ThresholdUsed (asymmetric strategies) and the wall time of the
execution (time.perf_counter around UpdatePipeline of a fresh filter, the inputs already
read: a first execution, every measure computed; reported, not asserted). Prints a
markdown table and writes it to <output>/real_data_table.md.

Asserts: a fresh InformationFusion with no property set (AUTO) takes each model for at
least 10 % of the foreground on every pair. Exits 77 (ctest SKIP_RETURN_CODE) when
../shared/data is absent.
"""
import os
import time

import numpy as np

import infofusion_rules as rules
from infofusion_pairs import PAIRS, open_pair, pair_files
from infofusion_testing import (Checker, fetch_image, field_value, load_plugin, parse_args,
                                point_array, require_data)

STRATEGIES = rules.STRATEGIES + ["AUTO"]

args = parse_args()
require_data(args, *pair_files())
simple = load_plugin(args, globals())
check = Checker()


def field_string(image, name):
    array = image.GetFieldData().GetAbstractArray(name)
    return None if array is None else array.GetValue(0)


def foreground_of(image):
    """The filter's foreground: where both models are valid, exactly where MI_A is finite
    (MI_A is AUTO's map too). Checked against ForegroundFraction."""
    a = point_array(image, field_string(image, "ArrayA")).astype(np.float64)
    b = point_array(image, field_string(image, "ArrayB")).astype(np.float64)
    both = np.isfinite(a) & np.isfinite(b)
    return np.isfinite(point_array(image, "MI_A")) & both, both


phantom = MultimodalHeadPhantom()  # noqa: F821
results = {}  # (pair, strategy) -> (share from B, threshold or None, seconds)
summary = {}
for label, file_a, file_b in PAIRS:
    a_port, b_port = open_pair(simple, args.data, file_a, file_b, phantom)
    for port in (a_port, b_port):
        port.UpdatePipeline()  # read (or generate) before any timing

    # The default output: a fresh filter, no property set.
    fusion = InformationFusion(InputA=a_port, InputB=b_port, OutputMeasureMaps="All")  # noqa: F821
    out = fetch_image(fusion)
    foreground, both = foreground_of(out)
    n = foreground.size
    fraction = field_value(out, "ForegroundFraction")
    check.check(round(fraction * n) == int(foreground.sum()),
                f"{label}: the foreground from MI_A ({int(foreground.sum())} voxels) is ForegroundFraction "
                f"{fraction:.6f} of {n}")
    source = point_array(out, "Source")
    share_b = float(np.mean(source[foreground] == 1))
    check.check(field_string(out, "Strategy") == "AUTO", f"{label}: the default strategy is AUTO")
    check.check(0.10 <= share_b <= 0.90, f"{label}: the default output takes each model for at least 10% "
                                         f"of the foreground (B: {100 * share_b:.1f}%)")
    summary[label] = (fraction, field_value(out, "ResampledB"), field_value(out, "OverlapFraction"), share_b,
                      field_string(out, "AutoRule"))
    simple.Delete(fusion)

    for strategy in STRATEGIES:
        fusion = InformationFusion(InputA=a_port, InputB=b_port, Strategy=strategy)  # noqa: F821
        start = time.perf_counter()
        fusion.UpdatePipeline()
        seconds = time.perf_counter() - start
        out = fetch_image(fusion)
        source = point_array(out, "Source")
        share = float(np.mean(source[foreground] == 1))
        threshold = field_value(out, "ThresholdUsed") if rules.is_asymmetric(strategy) else None
        check.check(field_string(out, "Strategy") == strategy, f"{label} {strategy}: the output names the strategy")
        check.check(field_value(out, "ForegroundFraction") == fraction,
                    f"{label} {strategy}: the same foreground as the default run")
        check.check(np.all(source[~foreground & both] == 0), f"{label} {strategy}: background voxels show A")
        results[(label, strategy)] = (share, threshold, seconds)
        print(f"{label:18s} {strategy:6s} from B {100 * share:6.2f}%  "
              f"T {'' if threshold is None else f'{threshold:.4f}':>7s}  {seconds:.3f} s", flush=True)
        simple.Delete(fusion)
    default = results[(label, "AUTO")][0]
    check.check(abs(default - summary[label][3]) < 1e-12, f"{label}: Strategy=AUTO set by hand gives the default's output")

lines = ["Real-data table: each strategy with the default properties otherwise (Foreground Automatic, "
         "ReferenceModel A, AutomaticThreshold on, Bins 256). 'from B' = share of the foreground voxels "
         "with Source = B; T = ThresholdUsed (bits, asymmetric strategies); s = wall time of a first "
         "execution (fresh filter, inputs already read; INFOFUSION_NUM_THREADS="
         f"{os.environ.get('INFOFUSION_NUM_THREADS', 'unset')}).", ""]
for label, _, _ in PAIRS:
    fraction, resampled, overlap, share_b, _ = summary[label]
    lines.append(f"- {label}: foreground {100 * fraction:.1f}% of the grid, overlap {100 * overlap:.1f}%, "
                 f"B resampled onto A: {'yes' if resampled else 'no'}; default output (AUTO): "
                 f"{100 * share_b:.1f}% from B")
lines.append("")
lines.append("| strategy | " + " | ".join(f"{label}: from B | T | s" for label, _, _ in PAIRS) + " |")
lines.append("|---|" + "---:|---:|---:|" * len(PAIRS))
for strategy in STRATEGIES:
    cells = []
    for label, _, _ in PAIRS:
        share, threshold, seconds = results[(label, strategy)]
        cells += [f"{100 * share:.1f}%", "" if threshold is None else f"{threshold:.3f}", f"{seconds:.2f}"]
    name = f"**{strategy}** (default)" if strategy == "AUTO" else strategy
    lines.append(f"| {name} | " + " | ".join(cells) + " |")
lines.append("")
for label, _, _ in PAIRS:
    lines.append(f"- {label}: `{summary[label][4]}`")
table = "\n".join(lines)
print(table)
with open(os.path.join(args.output, "real_data_table.md"), "w") as f:
    f.write(table + "\n")
print("wrote", os.path.join(args.output, "real_data_table.md"))
check.close()

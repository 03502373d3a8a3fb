"""SPEC section 9's objective quality table on the multimodal head phantom, for all 16
strategies, printed like the thesis's tables 6.3-6.5.

A = the phantom's CT, B = its MR-T1. For each tissue: the fraction of its voxels taken
from the expected modality (MR for parenchyma, ventricles, soft tissue and lesion; CT
for bone and sinuses), and the thesis's symbol (++ >= 0.9, + >= 0.6, - below).
Asymmetric strategies use R = A (CT) and the automatic threshold, T = R's global
measure (its average over the voxels): "more (less) than the model's average", a rule
with no tuning.
"""
import os

import numpy as np

import infofusion_rules as rules
from infofusion_testing import Checker, fetch_image, field_value, load_plugin, parse_args, point_array

args = parse_args(lambda p: p.add_argument("--dimensions", type=int, nargs=3, default=[128, 128, 96]))
simple = load_plugin(args, globals())
check = Checker()

# Label values of the phantom (Filters/Sources/Core/HeadPhantom.h) grouped into SPEC 9's tissues.
TISSUES = [("parenchyma", (6, 7), 1), ("ventricles", (5,), 1), ("soft tissue", (1, 2), 1),
           ("lesion", (8,), 1), ("bone", (3,), 0), ("sinuses", (4,), 0)]  # expected Source


def symbol(fraction):
    return "++" if fraction >= 0.9 else "+" if fraction >= 0.6 else "-"


phantom = MultimodalHeadPhantom(Dimensions=args.dimensions)  # noqa: F821
fusion = InformationFusion(InputA=simple.OutputPort(phantom, 0), InputB=simple.OutputPort(phantom, 1))  # noqa: F821
fusion.Bins = 256
labels = point_array(fetch_image(simple.OutputPort(phantom, 0)), "Label")
for name, values, _ in TISSUES:
    count = int(np.isin(labels, values).sum())
    check.check(count > 0, f"tissue {name} is present ({count} voxels)")

rows = []
for strategy in rules.STRATEGIES:
    fusion.Strategy = strategy
    fusion.ReferenceModel = "A"
    fusion.AutomaticThreshold = 1
    out = fetch_image(fusion)
    source = point_array(out, "Source")
    fractions = []
    for name, values, expected in TISSUES:
        mask = np.isin(labels, values)
        fractions.append(float(np.mean(source[mask] == expected)))
    check.check(all(0.0 <= f <= 1.0 for f in fractions), f"{strategy}: fractions are in [0, 1]")
    rows.append((strategy, fractions, field_value(out, "ThresholdUsed") if rules.is_asymmetric(strategy) else None))

header = f"{'strategy':9s}" + "".join(f"{name:>16s}" for name, _, _ in TISSUES) + "   ++  T (bits)"
lines = [f"Phantom {args.dimensions[0]}x{args.dimensions[1]}x{args.dimensions[2]}, Bins 256, "
         "A = CT, B = MR-T1; fraction of each tissue's voxels from its expected modality", header]
best = None
for strategy, fractions, threshold in rows:
    plus = sum(symbol(f) == "++" for f in fractions)
    cells = "".join(f"{f:11.3f} {symbol(f):>3s} " for f in fractions)
    lines.append(f"{strategy:9s}{cells}  {plus:2d}  {'' if threshold is None else f'{threshold:.3f}'}")
    if best is None or plus > best[1] or (plus == best[1] and sum(fractions) > best[2]):
        best = (strategy, plus, sum(fractions))
lines.append(f"best: {best[0]} with ++ on {best[1]} of 6 tissues")
table = "\n".join(lines)
print(table)
with open(os.path.join(args.output, "quality_table.txt"), "w") as f:
    f.write(table + "\n")
check.check(best[1] >= 4, f"the best strategy ({best[0]}) reaches ++ on at least 4 of 6 tissues ({best[1]})")
# The filter's default strategy is the table's best (the README says so).
default = InformationFusion(InputA=simple.OutputPort(phantom, 0), InputB=simple.OutputPort(phantom, 1))  # noqa: F821
check.check(default.Strategy == best[0] or dict((r[0], sum(symbol(f) == "++" for f in r[1])) for r in rows)[default.Strategy] == best[1],
            f"the default strategy {default.Strategy} is among the best of the table ({best[0]})")
check.close()

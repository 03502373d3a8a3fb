"""SPEC section 9's objective quality table on the multimodal head phantom, for every
strategy: the 20 rule strategies (SPEC 6's 16 and SPEC 11's MI2 NMI2 MI3 NMI3) and AUTO
(SPEC 11), each with Foreground 'All' and 'Automatic' (two tables), printed like the
thesis's tables 6.3-6.5.

A = the phantom's CT, B = its MR-T1. For each tissue: the fraction of its voxels taken
from the expected modality (MR for parenchyma, ventricles, soft tissue and lesion; CT
for bone and sinuses), and the thesis's symbol (++ >= 0.9, + >= 0.6, - below).
Asymmetric strategies use R = A (CT) and the automatic threshold, T = R's global
measure (its average over the counted voxels): "more (less) than the model's average", a
rule with no tuning.

Asserts: the default strategy is AUTO, and AUTO with Foreground Automatic reaches ++ on at
least 5 of the 6 tissues. The phantom's Dimensions, Spacing, Seed, CTNoise and MRNoise are
options, so ctest runs the same assertion on other phantoms (Python.QualityTable.*).
"""
import os

import numpy as np

import infofusion_rules as rules
from infofusion_testing import Checker, fetch_image, field_value, load_plugin, parse_args, point_array


def options(parser):
    parser.add_argument("--dimensions", type=int, nargs=3, default=[128, 128, 96])
    parser.add_argument("--spacing", type=float, nargs=3, default=[1.5, 1.5, 1.5])
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--ct-noise", type=float, default=6.0, help="CTNoise, HU")
    parser.add_argument("--mr-noise", type=float, default=0.02, help="MRNoise (fat = 1)")


args = parse_args(options)
simple = load_plugin(args, globals())
check = Checker()
STRATEGIES = rules.STRATEGIES + ["AUTO"]
FOREGROUNDS = ["All", "Automatic"]

# Label values of the phantom (Filters/Sources/Core/HeadPhantom.h) grouped into SPEC 9's tissues.
TISSUES = [("parenchyma", (6, 7), 1), ("ventricles", (5,), 1), ("soft tissue", (1, 2), 1),
           ("lesion", (8,), 1), ("bone", (3,), 0), ("sinuses", (4,), 0)]  # expected Source


def symbol(fraction):
    return "++" if fraction >= 0.9 else "+" if fraction >= 0.6 else "-"


phantom = MultimodalHeadPhantom(Dimensions=args.dimensions, Spacing=args.spacing, Seed=args.seed,  # noqa: F821
                                CTNoise=args.ct_noise, MRNoise=args.mr_noise)
fusion = InformationFusion(InputA=simple.OutputPort(phantom, 0), InputB=simple.OutputPort(phantom, 1))  # noqa: F821
fusion.Bins = 256
labels = point_array(fetch_image(simple.OutputPort(phantom, 0)), "Label")
masks = []
for name, values, _ in TISSUES:
    mask = np.isin(labels, values)
    masks.append(mask)
    check.check(mask.any(), f"tissue {name} is present ({int(mask.sum())} voxels)")

rows = {}  # foreground -> [(strategy, fractions, threshold)]
fractions_of_grid = {}
for foreground in FOREGROUNDS:
    fusion.Foreground = foreground
    rows[foreground] = []
    for strategy in STRATEGIES:
        fusion.Strategy = strategy
        fusion.ReferenceModel = "A"
        fusion.AutomaticThreshold = 1
        out = fetch_image(fusion)
        source = point_array(out, "Source")
        fractions = [float(np.mean(source[mask] == expected)) for mask, (_, _, expected) in zip(masks, TISSUES)]
        check.check(all(0.0 <= f <= 1.0 for f in fractions), f"{foreground} {strategy}: fractions are in [0, 1]")
        threshold = field_value(out, "ThresholdUsed") if rules.is_asymmetric(strategy) else None
        rows[foreground].append((strategy, fractions, threshold))
    fractions_of_grid[foreground] = field_value(out, "ForegroundFraction")


def plus_count(fractions):
    return sum(symbol(f) == "++" for f in fractions)


phantom_name = (f"Phantom {args.dimensions[0]}x{args.dimensions[1]}x{args.dimensions[2]}, spacing "
                f"{' '.join(f'{s:g}' for s in args.spacing)} mm, seed {args.seed}, CTNoise {args.ct_noise:g}, "
                f"MRNoise {args.mr_noise:g}, Bins 256, A = CT, B = MR-T1")
header = f"{'strategy':9s}" + "".join(f"{name:>16s}" for name, _, _ in TISSUES) + "   ++  T (bits)"
lines = []
best = {}
for foreground in FOREGROUNDS:
    lines += [f"{phantom_name}; Foreground {foreground} (ForegroundFraction "
              f"{fractions_of_grid[foreground]:.4f}); fraction of each tissue's voxels from its expected modality",
              header]
    for strategy, fractions, threshold in rows[foreground]:
        cells = "".join(f"{f:11.3f} {symbol(f):>3s} " for f in fractions)
        lines.append(f"{strategy:9s}{cells}  {plus_count(fractions):2d}  "
                     f"{'' if threshold is None else f'{threshold:.3f}'}")
        top = best.get(foreground)
        key = (plus_count(fractions), sum(fractions))
        if top is None or key > top[1]:
            best[foreground] = (strategy, key)
    lines.append(f"best: {best[foreground][0]} with ++ on {best[foreground][1][0]} of 6 tissues")
    lines.append("")
table = "\n".join(lines)
print(table)
with open(os.path.join(args.output, "quality_table.txt"), "w") as f:
    f.write(table + "\n")

auto = dict((r[0], r[1]) for r in rows["Automatic"])["AUTO"]
auto_plus = plus_count(auto)
check.check(auto_plus >= 5, f"AUTO (Foreground Automatic) reaches ++ on at least 5 of 6 tissues ({auto_plus}: "
                            + ", ".join(f"{name} {f:.3f}" for (name, _, _), f in zip(TISSUES, auto)) + ")")
default = InformationFusion(InputA=simple.OutputPort(phantom, 0), InputB=simple.OutputPort(phantom, 1))  # noqa: F821
check.check(default.Strategy == "AUTO", f"the default strategy is AUTO ({default.Strategy})")
check.check(default.Foreground == "Automatic", f"the default Foreground is Automatic ({default.Foreground})")
print(f"AUTO (Foreground Automatic): ++ on {auto_plus} of 6; best of the table: {best['Automatic'][0]} "
      f"({best['Automatic'][1][0]})")
check.close()

"""One labelled contact sheet of the strategies on the stroke pair (A = T1, B = FLAIR): SPEC 6's
16 and SPEC 11's MI2 NMI2 MI3 NMI3 and AUTO (the default).

For each strategy: the middle fused axial slice in red/green (FusedRedGreen: A red, B green)
and the 3D fused render ('Fusion Volume' where the plugin has it, else ParaView's 'Volume'
of Fused), under the strategy's name. Writes <output>/contact_sheet_stroke.png and checks
that every cell holds a picture and a label. One InformationFusion serves them all: its
measure cache makes a strategy change re-run the decision only.

    pvpython --force-offscreen-rendering contact_sheet_stroke.py --plugin InfoFusion.so \
        --data ../shared/data --output out/      (under xvfb-run -a on this machine)
"""
import os

import numpy as np

from infofusion_contact_sheet import (BACKGROUND, LABEL_HEIGHT, PAD, Sheet, covered_fraction,
                                      look_obliquely, middle_slice, render_view, show_fused,
                                      text_image)
from infofusion_images import read_png
from infofusion_testing import Checker, fetch_image, load_plugin, parse_args, require_data

STRATEGIES = ["MCE", "NMCE", "MMI", "NMMI", "MER", "NMER", "MEE", "NMEE",
              "CEMTT", "CELTT", "MIMTT", "MILTT", "ERMTT", "ERLTT", "EEMTT", "EELTT",
              "MI2", "NMI2", "MI3", "NMI3", "AUTO"]
COLUMNS = 4
ZOOM = 2                 # slice pixels per voxel
RENDER = 320             # the 3D render's side, pixels

args = parse_args(lambda p: p.add_argument("--fused-representation", default="auto",
                                           choices=["auto", "Fusion Volume", "Volume"]))
require_data(args, "stroke_T1.nii.gz", "stroke_FLAIR.nii.gz")
simple = load_plugin(args, globals())
check = Checker()

a = simple.OpenDataFile(os.path.join(args.data, "stroke_T1.nii.gz"))
b = simple.OpenDataFile(os.path.join(args.data, "stroke_FLAIR.nii.gz"))
fusion = InformationFusion(InputA=a, InputB=b)  # noqa: F821

# The 3D view, shared by the renders.
view = render_view(simple, RENDER)
rep = simple.Show(fusion, view)
available = list(rep.GetProperty("Representation").Available)
wanted = args.fused_representation
if wanted == "auto":
    wanted = "Fusion Volume" if "Fusion Volume" in available else "Volume"
check.check(wanted in available, f"representation {wanted!r} is available (have {available})")
fusion.UpdatePipeline()
info = fusion.GetDataInformation().DataInformation


def field_string(name):
    return info.GetFieldDataInformation().GetArrayInformation(name).GetStringValue(0)


show_fused(simple, rep, fusion, wanted, field_string("ArrayA"), field_string("ArrayB"))
look_obliquely(view, info.GetBounds())  # from the lesion's side (+x here)

cells = []
render_path = os.path.join(args.output, "render.png")
for strategy in STRATEGIES:
    fusion.Strategy = strategy
    image = fetch_image(fusion)
    rg = middle_slice(image, "FusedRedGreen")
    rg = np.repeat(np.repeat(rg, ZOOM, axis=0), ZOOM, axis=1)
    check.check(rg[:, :, 0].max() > 0 or rg[:, :, 1].max() > 0, f"{strategy}: the red/green slice is not black")
    simple.SaveScreenshot(render_path, view, ImageResolution=[RENDER, RENDER])
    render = read_png(render_path)
    covered = covered_fraction(render)
    check.check(covered > 0.05, f"{strategy}: the 3D render covers {covered:.1%} of its pixels (> 5%)")
    cells.append((strategy, rg, render))
    print(f"{strategy}: slice {rg.shape[1]}x{rg.shape[0]}, render covers {covered:.1%}")

# The sheet: COLUMNS x rows cells of [label / slice | render].
slice_h, slice_w = cells[0][1].shape[:2]
bins = int(fusion.Bins[0]) if hasattr(fusion.Bins, '__len__') else int(fusion.Bins)
sheet = Sheet(len(cells), COLUMNS, LABEL_HEIGHT + max(slice_h, RENDER), slice_w + PAD + RENDER,
              f"InfoFusion, stroke pair: A = T1 (red), B = FLAIR (green); middle axial slice "
              f"and 3D ({wanted}); Bins {bins}")
label_pixels = []
for index, (strategy, rg, render) in enumerate(cells):
    top, left = sheet.cell_corner(index)
    label = text_image(strategy, size=28)
    label_pixels.append(int(np.count_nonzero(np.any(label != BACKGROUND, axis=2))))
    sheet.paste(top, left, label)
    sheet.paste(top + LABEL_HEIGHT, left, rg)
    sheet.paste(top + LABEL_HEIGHT, left + slice_w + PAD, render)
    check.check(label.shape[0] <= LABEL_HEIGHT and label.shape[1] <= sheet.cell_w,
                f"{strategy}: the label fits its strip")
check.check(min(label_pixels) > 100, f"every label has drawn pixels (fewest {min(label_pixels)})")

path = os.path.join(args.output, "contact_sheet_stroke.png")
sheet.write(path, check)
os.remove(render_path)
# Different strategies choose different voxels, so the cells must not all be one picture.
distinct = len({cell[1].tobytes() for cell in cells})
check.check(distinct >= 8, f"{distinct} distinct red/green slices among {len(cells)} strategies (>= 8)")
distinct = len({cell[2].tobytes() for cell in cells})
check.check(distinct >= 8, f"{distinct} distinct 3D renders among {len(cells)} strategies (>= 8)")
# Red/green on the sheet: CEMTT and CELTT split the brain at the same T the other way round,
# so where one slice is red (A) the other is green (B); with the background left out (the
# default foreground) both show both models.
slices = {strategy: rg for strategy, rg, _ in cells}
red = lambda rg: (rg[:, :, 0] > 0) & (rg[:, :, 1] == 0)  # noqa: E731
green = lambda rg: (rg[:, :, 1] > 0) & (rg[:, :, 0] == 0)  # noqa: E731
coloured = red(slices["CEMTT"]) | green(slices["CEMTT"])
agree = float(np.mean(red(slices["CEMTT"])[coloured] == green(slices["CELTT"])[coloured]))
check.check(agree >= 0.99, f"CELTT's slice is green where CEMTT's is red ({agree:.4f} of the coloured pixels)")
share = float(np.mean(red(slices["CEMTT"])[coloured]))
check.check(0.1 <= share <= 0.9, f"CEMTT shows both models on the brain (A on {share:.1%} of it)")
print("wrote", path)
# pvpython crashes in its exit-time teardown after rendering unless the session is closed.
simple.Disconnect()
check.close()

"""A labelled contact sheet of the default output (AUTO, no property set) on the real-data
table's pairs (infofusion_pairs.py): stroke T1/FLAIR, avg152T1/PET, avg152T1/SPECT (SPECT
x-mirrored, resampled onto A), the porcine CT/T2 (the T2 registered onto the CT with the
registration's defaults) and the default phantom (CT/MR-T1).

For each pair: the middle axial slice of FusedRedGreen (A red, B green) and the 3D render
('Fusion Volume' in Red-Green, where the plugin has it; else ParaView's 'Volume' of Fused),
under the pair's name and AUTO's share of the foreground from B. Writes
<output>/contact_sheet_auto.png and checks that every cell holds a picture with both
colours. Exits 77 (ctest SKIP_RETURN_CODE) when ../shared/data is absent.

    xvfb-run -a pvpython --force-offscreen-rendering contact_sheet_auto.py \
        --plugin InfoFusion.so --data ../shared/data --output out/
"""
import os

import numpy as np

from infofusion_contact_sheet import (BACKGROUND, LABEL_HEIGHT, PAD, Sheet, covered_fraction,
                                      look_obliquely, middle_slice, render_view, show_fused,
                                      text_image)
from infofusion_images import read_png
from infofusion_pairs import PAIRS, open_pair, pair_files
from infofusion_testing import Checker, fetch_image, load_plugin, parse_args, point_array, require_data

COLUMNS = 2
CELL = 320               # the slice's box and the 3D render's side, pixels

args = parse_args()
require_data(args, *pair_files())
simple = load_plugin(args, globals())
check = Checker()


def fit(rgb, side):
    """Nearest-neighbour zoom by a whole factor to fit side x side, centred on the background."""
    zoom = max(1, side // max(rgb.shape[:2]))
    rgb = np.repeat(np.repeat(rgb, zoom, axis=0), zoom, axis=1)[:side, :side]
    box = np.empty((side, side, 3), np.uint8)
    box[:] = BACKGROUND
    top, left = (side - rgb.shape[0]) // 2, (side - rgb.shape[1]) // 2
    box[top:top + rgb.shape[0], left:left + rgb.shape[1]] = rgb
    return box


view = render_view(simple, CELL)
render_path = os.path.join(args.output, "render.png")
phantom = MultimodalHeadPhantom()  # noqa: F821
cells = []
for label, file_a, file_b in PAIRS:
    a, b = open_pair(simple, args.data, file_a, file_b, phantom, label,
                               MultimodalRegistration)  # noqa: F821
    # No property set but the maps (AUTO reads none; MI_A is shown beside it).
    fusion = InformationFusion(InputA=a, InputB=b, OutputMeasureMaps="All")  # noqa: F821
    image = fetch_image(fusion)
    info = fusion.GetDataInformation().DataInformation
    field = info.GetFieldDataInformation()
    name_a = field.GetArrayInformation("ArrayA").GetStringValue(0)
    name_b = field.GetArrayInformation("ArrayB").GetStringValue(0)
    check.check(field.GetArrayInformation("Strategy").GetStringValue(0) == "AUTO", f"{label}: the default is AUTO")
    mi = point_array(image, "MI_A")
    source = point_array(image, "Source")
    share_b = float(np.mean(source[np.isfinite(mi)] == 1))
    rg = middle_slice(image, "FusedRedGreen")
    check.check(rg[:, :, 0].max() > 0 and rg[:, :, 1].max() > 0, f"{label}: the slice has red (A) and green (B)")

    rep = simple.Show(fusion, view)
    available = list(rep.GetProperty("Representation").Available)
    wanted = "Fusion Volume" if "Fusion Volume" in available else "Volume"
    show_fused(simple, rep, fusion, wanted, name_a, name_b)
    # The upper half cropped away (thesis section 3.6), so the cut shows the inside.
    bounds = info.GetBounds()
    if wanted == "Fusion Volume":
        rep.UseCropping = 1
        rep.CroppingOrigin = [0.0, 0.0, 0.5 * bounds[4]]  # planes = origin + bounds * scale
        rep.CroppingScale = [1.0, 1.0, 0.5]
    look_obliquely(view, bounds)
    simple.SaveScreenshot(render_path, view, ImageResolution=[CELL, CELL])
    render = read_png(render_path)
    simple.Hide(fusion, view)
    covered = covered_fraction(render)
    check.check(covered > 0.05, f"{label}: the 3D render covers {covered:.1%} of its pixels (> 5%)")
    if wanted == "Fusion Volume":
        red = np.mean(render[..., 0].astype(int) > render[..., 1].astype(int) + 30)
        green = np.mean(render[..., 1].astype(int) > render[..., 0].astype(int) + 30)
        print(f"{label}: the 3D render is {red:.1%} red (A) and {green:.1%} green (B) pixels")
    cells.append((f"{label}: AUTO, {100 * share_b:.0f}% from B", fit(rg, CELL), render))
    print(f"{label}: {100 * share_b:.1f}% of the foreground from B; slice {rg.shape[1]}x{rg.shape[0]}, "
          f"render ({wanted}) covers {covered:.1%}")

# The sheet: COLUMNS x rows cells of [label / slice | render].
sheet = Sheet(len(cells), COLUMNS, LABEL_HEIGHT + CELL, 2 * CELL + PAD,
              "InfoFusion defaults (AUTO): A red, B green; middle axial slice and 3D")
for index, (text, rg, render) in enumerate(cells):
    top, left = sheet.cell_corner(index)
    sheet.paste(top, left, text_image(text, size=22)[:LABEL_HEIGHT, :sheet.cell_w])
    sheet.paste(top + LABEL_HEIGHT, left, rg)
    sheet.paste(top + LABEL_HEIGHT, left + CELL + PAD, render)

path = os.path.join(args.output, "contact_sheet_auto.png")
sheet.write(path, check)
os.remove(render_path)
check.check(len({cell[2].tobytes() for cell in cells}) == len(cells), "every pair's 3D render differs")
print("wrote", path)
# pvpython crashes in its exit-time teardown after rendering unless the session is closed.
simple.Disconnect()
check.close()

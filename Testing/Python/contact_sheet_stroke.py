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
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter
from vtkmodules.vtkRenderingCore import vtkTextProperty, vtkTextRenderer
import vtkmodules.vtkRenderingFreeType  # noqa: F401  (the text renderer's implementation)

from infofusion_testing import (Checker, fetch_image, load_plugin, parse_args,
                                point_array, require_data)

STRATEGIES = ["MCE", "NMCE", "MMI", "NMMI", "MER", "NMER", "MEE", "NMEE",
              "CEMTT", "CELTT", "MIMTT", "MILTT", "ERMTT", "ERLTT", "EEMTT", "EELTT",
              "MI2", "NMI2", "MI3", "NMI3", "AUTO"]
COLUMNS = 4
ZOOM = 2                 # slice pixels per voxel
RENDER = 320             # the 3D render's side, pixels
LABEL_HEIGHT = 40
PAD = 8
BACKGROUND = (32, 32, 40)
RENDER_BACKGROUND = (0.0, 0.0, 0.0)

args = parse_args(lambda p: p.add_argument("--fused-representation", default="auto",
                                           choices=["auto", "Fusion Volume", "Volume"]))
require_data(args, "stroke_T1.nii.gz", "stroke_FLAIR.nii.gz")
simple = load_plugin(args, globals())
check = Checker()

a = simple.OpenDataFile(os.path.join(args.data, "stroke_T1.nii.gz"))
b = simple.OpenDataFile(os.path.join(args.data, "stroke_FLAIR.nii.gz"))
fusion = InformationFusion(InputA=a, InputB=b)  # noqa: F821


def png_to_array(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h, _ = image.GetDimensions()
    scalars = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars())
    rgb = scalars.reshape(h, w, -1)[:, :, :3]
    return rgb[::-1].copy()          # VTK's rows run bottom-up


def write_png(rgb, path):
    h, w = rgb.shape[:2]
    image = vtkImageData()
    image.SetDimensions(w, h, 1)
    array = numpy_support.numpy_to_vtk(np.ascontiguousarray(rgb[::-1].reshape(-1, 3)), deep=True)
    array.SetName("rgb")
    image.GetPointData().SetScalars(array)
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(image)
    writer.Write()


def text_image(text, size=24):
    """The label as an RGB numpy image, white on the sheet's background (vtkTextRenderer)."""
    prop = vtkTextProperty()
    prop.SetFontSize(size)
    prop.SetBold(True)
    prop.SetColor(1.0, 1.0, 1.0)
    prop.SetFontFamilyToArial()
    image = vtkImageData()
    renderer = vtkTextRenderer.GetInstance()
    if not renderer.RenderString(prop, text, image, [0, 0], 72):
        raise RuntimeError(f"could not render the label {text!r}")
    w, h, _ = image.GetDimensions()
    rgba = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, 4)[::-1]
    alpha = rgba[:, :, 3:4].astype(np.float64) / 255.0
    back = np.array(BACKGROUND, dtype=np.float64)
    return (alpha * rgba[:, :, :3] + (1.0 - alpha) * back).round().astype(np.uint8)


def middle_slice(image, name):
    dims = image.GetDimensions()
    values = point_array(image, name)
    comps = image.GetPointData().GetArray(name).GetNumberOfComponents()
    volume = values.reshape(dims[2], dims[1], dims[0], comps)
    return volume[dims[2] // 2][::-1]      # image rows top-down: flip y


# The 3D view, shared by the 16 renders.
view = simple.CreateView("RenderView")
view.ViewSize = [RENDER, RENDER]
view.OrientationAxesVisibility = 0
view.Background = list(RENDER_BACKGROUND)
view.UseColorPaletteForBackground = 0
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


name_a, name_b = field_string("ArrayA"), field_string("ArrayB")
if wanted == "Fusion Volume":
    rep.SetRepresentationType("Fusion Volume")
    rep.FusionColorMode = "Red-Green"     # the thesis's 3D figures: A red, B green
    simple.ColorBy(rep, ("POINTS", name_a))
    rep.LookupTableB = simple.GetColorTransferFunction(name_b)
    rep.ScalarOpacityFunctionB = simple.GetOpacityTransferFunction(name_b)
    for name in (name_a, name_b):
        low, high = fusion.PointData[name].GetRange()
        simple.GetColorTransferFunction(name).RescaleTransferFunction(low, high)
        simple.GetOpacityTransferFunction(name).RescaleTransferFunction(low, high)
else:
    rep.SetRepresentationType("Volume")
    simple.ColorBy(rep, ("POINTS", "Fused"))
    lut = simple.GetColorTransferFunction("Fused")
    lut.ApplyPreset("Grayscale", True)
    lut.RescaleTransferFunction(0.0, 1.0)
    simple.GetOpacityTransferFunction("Fused").RescaleTransferFunction(0.0, 1.0)
# An oblique parallel view from the front, above and the lesion's side (+x, +y, +z here),
# filling the render.
bounds = info.GetBounds()
centre = np.array([(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2])
size = max(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])
direction = np.array([0.55, 0.65, 0.52]) / np.linalg.norm([0.55, 0.65, 0.52])
view.CameraParallelProjection = 1
view.CameraFocalPoint = list(centre)
view.CameraPosition = list(centre + 3 * size * direction)
view.CameraViewUp = [0.0, 0.0, 1.0]
view.CameraParallelScale = 0.42 * size

cells = []
render_path = os.path.join(args.output, "render.png")
for strategy in STRATEGIES:
    fusion.Strategy = strategy
    image = fetch_image(fusion)
    rg = middle_slice(image, "FusedRedGreen")
    rg = np.repeat(np.repeat(rg, ZOOM, axis=0), ZOOM, axis=1)
    check.check(rg[:, :, 0].max() > 0 or rg[:, :, 1].max() > 0, f"{strategy}: the red/green slice is not black")
    simple.SaveScreenshot(render_path, view, ImageResolution=[RENDER, RENDER])
    render = png_to_array(render_path)
    back = np.array(RENDER_BACKGROUND) * 255
    covered = np.mean(np.any(np.abs(render.astype(int) - back) > 10, axis=2))
    check.check(covered > 0.05, f"{strategy}: the 3D render covers {covered:.1%} of its pixels (> 5%)")
    cells.append((strategy, rg, render))
    print(f"{strategy}: slice {rg.shape[1]}x{rg.shape[0]}, render covers {covered:.1%}")

# The sheet: COLUMNS x rows cells of [label / slice | render].
slice_h, slice_w = cells[0][1].shape[:2]
cell_h = LABEL_HEIGHT + max(slice_h, RENDER)
cell_w = slice_w + PAD + RENDER
rows = (len(cells) + COLUMNS - 1) // COLUMNS
title_h = 56
sheet = np.empty((title_h + rows * (cell_h + PAD) + PAD, COLUMNS * (cell_w + PAD) + PAD, 3), np.uint8)
sheet[:] = BACKGROUND
title = text_image(f"InfoFusion, stroke pair: A = T1 (red), B = FLAIR (green); middle axial slice "
                   f"and 3D ({wanted}); Bins {int(fusion.Bins[0]) if hasattr(fusion.Bins, '__len__') else int(fusion.Bins)}",
                   size=26)
sheet[PAD:PAD + title.shape[0], PAD:PAD + min(title.shape[1], sheet.shape[1] - PAD)] = \
    title[:, :sheet.shape[1] - PAD - PAD]
label_pixels = []
for index, (strategy, rg, render) in enumerate(cells):
    top = title_h + (index // COLUMNS) * (cell_h + PAD)
    left = PAD + (index % COLUMNS) * (cell_w + PAD)
    label = text_image(strategy, size=28)
    label_pixels.append(int(np.count_nonzero(np.any(label != BACKGROUND, axis=2))))
    sheet[top:top + label.shape[0], left:left + label.shape[1]] = label
    y = top + LABEL_HEIGHT
    sheet[y:y + slice_h, left:left + slice_w] = rg
    sheet[y:y + RENDER, left + slice_w + PAD:left + slice_w + PAD + RENDER] = render
    check.check(label.shape[0] <= LABEL_HEIGHT and label.shape[1] <= cell_w,
                f"{strategy}: the label fits its strip")
check.check(min(label_pixels) > 100, f"every label has drawn pixels (fewest {min(label_pixels)})")

path = os.path.join(args.output, "contact_sheet_stroke.png")
write_png(sheet, path)
os.remove(render_path)
written = png_to_array(path)
check.check(written.shape == sheet.shape, f"the sheet reads back at {written.shape}")
check.check(np.array_equal(written, sheet), "the sheet reads back unchanged")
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

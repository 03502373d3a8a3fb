"""A labelled contact sheet of the default output (AUTO, no property set) on the real-data
table's pairs: stroke T1/FLAIR, avg152T1/PET, avg152T1/SPECT (SPECT x-mirrored, resampled
onto A) and the default phantom (CT/MR-T1).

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
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter
from vtkmodules.vtkRenderingCore import vtkTextProperty, vtkTextRenderer
import vtkmodules.vtkRenderingFreeType  # noqa: F401  (the text renderer's implementation)

from infofusion_testing import (Checker, fetch_image, load_plugin, parse_args,
                                point_array, require_data)

PAIRS = [("stroke T1 / FLAIR", "stroke_T1.nii.gz", "stroke_FLAIR.nii.gz"),
         ("avg152T1 / PET", "spm_avg152T1.nii.gz", "spm_PET.nii.gz"),
         ("avg152T1 / SPECT (mirrored)", "spm_avg152T1.nii.gz", "spm_SPECT.nii.gz"),
         ("phantom CT / MR", None, None)]
COLUMNS = 2
CELL = 320               # the slice's box and the 3D render's side, pixels
LABEL_HEIGHT = 40
PAD = 8
BACKGROUND = (32, 32, 40)
RENDER_BACKGROUND = (0.0, 0.0, 0.0)

args = parse_args()
require_data(args, *sorted({name for _, a, b in PAIRS for name in (a, b) if name}))
simple = load_plugin(args, globals())
check = Checker()


def png_to_array(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h, _ = image.GetDimensions()
    scalars = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars())
    return scalars.reshape(h, w, -1)[:, :, :3][::-1].copy()  # VTK's rows run bottom-up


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
    """The label as an RGB numpy image, white on the sheet's background."""
    prop = vtkTextProperty()
    prop.SetFontSize(size)
    prop.SetBold(True)
    prop.SetColor(1.0, 1.0, 1.0)
    prop.SetFontFamilyToArial()
    image = vtkImageData()
    if not vtkTextRenderer.GetInstance().RenderString(prop, text, image, [0, 0], 72):
        raise RuntimeError(f"could not render the label {text!r}")
    w, h, _ = image.GetDimensions()
    rgba = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, 4)[::-1]
    alpha = rgba[:, :, 3:4].astype(np.float64) / 255.0
    return (alpha * rgba[:, :, :3] + (1.0 - alpha) * np.array(BACKGROUND, float)).round().astype(np.uint8)


def middle_slice(image, name):
    dims = image.GetDimensions()
    volume = point_array(image, name).reshape(dims[2], dims[1], dims[0], -1)
    return volume[dims[2] // 2][::-1]  # image rows top-down: flip y


def fit(rgb, side):
    """Nearest-neighbour zoom by a whole factor to fit side x side, centred on the background."""
    zoom = max(1, side // max(rgb.shape[:2]))
    rgb = np.repeat(np.repeat(rgb, zoom, axis=0), zoom, axis=1)[:side, :side]
    box = np.empty((side, side, 3), np.uint8)
    box[:] = BACKGROUND
    top, left = (side - rgb.shape[0]) // 2, (side - rgb.shape[1]) // 2
    box[top:top + rgb.shape[0], left:left + rgb.shape[1]] = rgb
    return box


view = simple.CreateView("RenderView")
view.ViewSize = [CELL, CELL]
view.OrientationAxesVisibility = 0
view.Background = list(RENDER_BACKGROUND)
view.UseColorPaletteForBackground = 0
render_path = os.path.join(args.output, "render.png")
phantom = MultimodalHeadPhantom()  # noqa: F821
cells = []
for label, file_a, file_b in PAIRS:
    if file_a:
        a = simple.OpenDataFile(os.path.join(args.data, file_a))
        b = simple.OpenDataFile(os.path.join(args.data, file_b))
    else:
        a, b = simple.OutputPort(phantom, 0), simple.OutputPort(phantom, 1)
    fusion = InformationFusion(InputA=a, InputB=b)  # noqa: F821  (no property set: AUTO)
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
    if wanted == "Fusion Volume":
        rep.SetRepresentationType("Fusion Volume")
        rep.FusionColorMode = "Red-Green"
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
    # The upper half cropped away (thesis section 3.6), so the cut shows the inside; an
    # oblique parallel view from the front, above and the right (+x, +y, +z), filling the render.
    bounds = info.GetBounds()
    if wanted == "Fusion Volume":
        rep.UseCropping = 1
        rep.CroppingOrigin = [0.0, 0.0, 0.5 * bounds[4]]  # planes = origin + bounds * scale
        rep.CroppingScale = [1.0, 1.0, 0.5]
    centre = np.array([(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2])
    size = max(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])
    direction = np.array([0.55, 0.65, 0.52]) / np.linalg.norm([0.55, 0.65, 0.52])
    view.CameraParallelProjection = 1
    view.CameraFocalPoint = list(centre)
    view.CameraPosition = list(centre + 3 * size * direction)
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraParallelScale = 0.42 * size
    simple.SaveScreenshot(render_path, view, ImageResolution=[CELL, CELL])
    render = png_to_array(render_path)
    simple.Hide(fusion, view)
    back = np.array(RENDER_BACKGROUND) * 255
    covered = np.mean(np.any(np.abs(render.astype(int) - back) > 10, axis=2))
    check.check(covered > 0.05, f"{label}: the 3D render covers {covered:.1%} of its pixels (> 5%)")
    if wanted == "Fusion Volume":
        red = np.mean(render[..., 0].astype(int) > render[..., 1].astype(int) + 30)
        green = np.mean(render[..., 1].astype(int) > render[..., 0].astype(int) + 30)
        print(f"{label}: the 3D render is {red:.1%} red (A) and {green:.1%} green (B) pixels")
    cells.append((f"{label}: AUTO, {100 * share_b:.0f}% from B", fit(rg, CELL), render))
    print(f"{label}: {100 * share_b:.1f}% of the foreground from B; slice {rg.shape[1]}x{rg.shape[0]}, "
          f"render ({wanted}) covers {covered:.1%}")

cell_h = LABEL_HEIGHT + CELL
cell_w = 2 * CELL + PAD
rows = (len(cells) + COLUMNS - 1) // COLUMNS
title_h = 56
sheet = np.empty((title_h + rows * (cell_h + PAD) + PAD, COLUMNS * (cell_w + PAD) + PAD, 3), np.uint8)
sheet[:] = BACKGROUND
title = text_image("InfoFusion defaults (AUTO): A red, B green; middle axial slice and 3D", size=26)
sheet[PAD:PAD + title.shape[0], PAD:PAD + min(title.shape[1], sheet.shape[1] - 2 * PAD)] = \
    title[:, :sheet.shape[1] - 2 * PAD]
for index, (text, rg, render) in enumerate(cells):
    top = title_h + (index // COLUMNS) * (cell_h + PAD)
    left = PAD + (index % COLUMNS) * (cell_w + PAD)
    label = text_image(text, size=22)[:LABEL_HEIGHT, :cell_w]
    sheet[top:top + label.shape[0], left:left + label.shape[1]] = label
    y = top + LABEL_HEIGHT
    sheet[y:y + CELL, left:left + CELL] = rg
    sheet[y:y + CELL, left + CELL + PAD:left + 2 * CELL + PAD] = render

path = os.path.join(args.output, "contact_sheet_auto.png")
write_png(sheet, path)
os.remove(render_path)
written = png_to_array(path)
check.check(np.array_equal(written, sheet), "the sheet reads back unchanged")
check.check(len({cell[2].tobytes() for cell in cells}) == len(cells), "every pair's 3D render differs")
print("wrote", path)
# pvpython crashes in its exit-time teardown after rendering unless the session is closed.
simple.Disconnect()
check.close()

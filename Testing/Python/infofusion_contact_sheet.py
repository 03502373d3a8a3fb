"""Shared parts of the contact sheets (contact_sheet_stroke.py, contact_sheet_auto.py): the
render view and its oblique camera, the fused volume's 3D representation, middle slices,
labels drawn by VTK's text renderer, and the sheet's layout, written and read back. Not a
test by itself."""
import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkRenderingCore import vtkTextProperty, vtkTextRenderer
import vtkmodules.vtkRenderingFreeType  # noqa: F401  (the text renderer's implementation)

from infofusion_images import read_png, write_png
from infofusion_testing import point_array

BACKGROUND = (32, 32, 40)            # the sheet's
RENDER_BACKGROUND = (0.0, 0.0, 0.0)  # the 3D renders'
LABEL_HEIGHT = 40                    # a cell's label strip, above its pictures
PAD = 8                              # between cells, and around the sheet
TITLE_HEIGHT = 56


def text_image(text, size=24):
    """The label as an RGB numpy image, white on the sheet's background (vtkTextRenderer)."""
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
    back = np.array(BACKGROUND, dtype=np.float64)
    return (alpha * rgba[:, :, :3] + (1.0 - alpha) * back).round().astype(np.uint8)


def middle_slice(image, name):
    """The middle axial (z) slice of a point array as (y, x, components), rows top-down."""
    dims = image.GetDimensions()
    volume = point_array(image, name).reshape(dims[2], dims[1], dims[0], -1)
    return volume[dims[2] // 2][::-1]  # image rows top-down: flip y


def render_view(simple, side):
    """A side x side render view on RENDER_BACKGROUND, without orientation axes."""
    view = simple.CreateView("RenderView")
    view.ViewSize = [side, side]
    view.OrientationAxesVisibility = 0
    view.Background = list(RENDER_BACKGROUND)
    view.UseColorPaletteForBackground = 0
    return view


def show_fused(simple, rep, fusion, representation, name_a, name_b):
    """The fusion's 3D picture: "Fusion Volume" in Red-Green (A red, B green, as the
    thesis's 3D figures), A and B through their own arrays' transfer functions over their
    ranges; or ParaView's "Volume" of Fused, grey over [0, 1]."""
    if representation == "Fusion Volume":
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


def look_obliquely(view, bounds):
    """An oblique parallel view from the front, above and the right (+x, +y, +z) onto the
    centre of the bounds, filling the render."""
    centre = np.array([(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2])
    size = max(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])
    direction = np.array([0.55, 0.65, 0.52]) / np.linalg.norm([0.55, 0.65, 0.52])
    view.CameraParallelProjection = 1
    view.CameraFocalPoint = list(centre)
    view.CameraPosition = list(centre + 3 * size * direction)
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraParallelScale = 0.42 * size


def covered_fraction(render):
    """The fraction of a render's pixels that differ from RENDER_BACKGROUND by more than 10."""
    back = np.array(RENDER_BACKGROUND) * 255
    return np.mean(np.any(np.abs(render.astype(int) - back) > 10, axis=2))


class Sheet:
    """The sheet's pixels: a title across the top, then `count` cells of cell_h x cell_w,
    `columns` a row, PAD apart, on BACKGROUND."""

    def __init__(self, count, columns, cell_h, cell_w, title, title_size=26):
        self.columns, self.cell_h, self.cell_w = columns, cell_h, cell_w
        rows = (count + columns - 1) // columns
        self.pixels = np.empty((TITLE_HEIGHT + rows * (cell_h + PAD) + PAD, columns * (cell_w + PAD) + PAD, 3),
                               np.uint8)
        self.pixels[:] = BACKGROUND
        picture = text_image(title, size=title_size)
        room = self.pixels.shape[1] - 2 * PAD
        self.paste(PAD, PAD, picture[:, :room])

    def cell_corner(self, index):
        """(top, left) of cell `index`."""
        return (TITLE_HEIGHT + (index // self.columns) * (self.cell_h + PAD),
                PAD + (index % self.columns) * (self.cell_w + PAD))

    def paste(self, top, left, picture):
        self.pixels[top:top + picture.shape[0], left:left + picture.shape[1]] = picture

    def write(self, path, check):
        """Writes the sheet as a PNG and checks that it reads back unchanged."""
        write_png(self.pixels, path)
        written = read_png(path)
        check.check(written.shape == self.pixels.shape, f"the sheet reads back at {written.shape}")
        check.check(np.array_equal(written, self.pixels), "the sheet reads back unchanged")

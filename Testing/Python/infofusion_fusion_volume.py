"""The fused phantom's "Fusion Volume" picture, as test_fusion_volume_representation.py
compares it with its baseline, test_parallel_fusion_volume.py renders it on N ranks and
scripts/result_hashes.py hashes it: a black view without the orientation axes, A (CT) and
B (MR-T1) through fixed transfer functions, seen from the front left, a little above.
Each function takes paraview.simple as `simple` (pvbatch imports it late)."""
import os

SIZE = [360, 360]
# Front-left, a little above (x left-right, y posterior-anterior, z inferior-superior).
FRONT_LEFT = [-208.0, 264.0, 136.0]


def points(pairs):
    """ParaView's opacity points (x, y, midpoint, sharpness) from (x, y) pairs."""
    return [v for i in range(0, len(pairs), 2) for v in (pairs[i], pairs[i + 1], 0.5, 0.0)]


def black_view(simple, size):
    """A render view of `size` pixels, black, without the orientation axes."""
    view = simple.CreateView("RenderView")
    view.ViewSize = size
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    return view


def show_fusion_volume(simple, source, view):
    """`source` (A = CT, B = MR_T1) shown as "Fusion Volume", coloured by CT, 2 mm a unit
    of opacity."""
    rep = simple.Show(source, view)
    rep.SetRepresentationType("Fusion Volume")
    simple.ColorBy(rep, ("POINTS", "CT"))  # A's transfer functions are the colouring array's
    rep.ScalarOpacityUnitDistance = 2.0
    return rep


def phantom_transfer_functions(simple):
    """ParaView's per-array transfer functions of CT and MR_T1, set to the pictures' fixed
    ones and locked there; returns (lut_a, opacity_a, lut_b, opacity_b)."""
    # A (CT): bone ivory; soft tissue and air transparent.
    lut_a = simple.GetColorTransferFunction("CT")
    lut_a.AutomaticRescaleRangeMode = "Never"
    lut_a.RGBPoints = [-1000.0, 0.0, 0.0, 0.0, 200.0, 0.55, 0.45, 0.35, 1100.0, 1.0, 0.97, 0.88,
                       3071.0, 1.0, 1.0, 1.0]
    opacity_a = simple.GetOpacityTransferFunction("CT")
    opacity_a.Points = points([-1024.0, 0.0, 250.0, 0.0, 700.0, 0.2, 1100.0, 0.8, 3071.0, 0.8])
    # B (MR-T1, fat = 1): CSF (0.2) blue, the lesion (0.4) yellow, both opaque; grey and
    # white matter (0.6, 0.8) and scalp and fat (0.9, 1) a faint haze.
    lut_b = simple.GetColorTransferFunction("MR_T1")
    lut_b.AutomaticRescaleRangeMode = "Never"
    lut_b.RGBPoints = [0.0, 0.0, 0.0, 0.0, 0.2, 0.15, 0.35, 1.0, 0.4, 1.0, 0.85, 0.1, 0.6, 0.75, 0.45,
                       0.4, 0.8, 0.95, 0.85, 0.75, 1.0, 1.0, 0.9, 0.7]
    opacity_b = simple.GetOpacityTransferFunction("MR_T1")
    opacity_b.Points = points([0.0, 0.0, 0.13, 0.0, 0.2, 0.25, 0.27, 0.0, 0.36, 0.0, 0.4, 0.5, 0.44,
                               0.0, 0.5, 0.002, 0.85, 0.002, 0.92, 0.006, 1.0, 0.006])
    return lut_a, opacity_a, lut_b, opacity_b


def aim(simple, view, position=FRONT_LEFT, focal_point=(0.0, 0.0, 0.0)):
    """Renders once (ParaView's first render resets the camera), then points the camera
    from `position` at `focal_point`, z up, 30 degrees, in perspective."""
    simple.Render(view)
    view.CameraPosition = list(position)
    view.CameraFocalPoint = list(focal_point)
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraViewAngle = 30.0
    view.CameraParallelProjection = 0


def crop_top_half(rep, bounds):
    """Crops away the top half (z above the middle of `bounds`) to show the inside (thesis
    section 3.6): planes = origin + bounds * scale."""
    rep.UseCropping = 1
    rep.CroppingOrigin = [0.0, 0.0, 0.5 * bounds[4]]
    rep.CroppingScale = [1.0, 1.0, 0.5]


def screenshot(simple, view, folder, name, size):
    """Renders `view` and saves it, opaque, as folder/name.png at `size`; returns the path."""
    path = os.path.join(folder, name + ".png")
    simple.Render(view)
    simple.SaveScreenshot(path, view, ImageResolution=size, TransparentBackground=0)
    return path

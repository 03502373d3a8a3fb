"""InfoFusion's main job, in pvpython.

    pvpython scripts/fuse.py --plugin build/lib/paraview-5.11/plugins/InfoFusion/InfoFusion.so \
        --output out/ [--a CT.nii.gz --b MR.nii.gz] [--strategy NMCE] [--bins 256]

Without --a/--b it fuses the built-in multimodal head phantom's CT (A) and MR-T1 (B).
Writes fused.vti (every output array) and PNG pictures of the middle axial slice:
A, B, the fused slice in red/green, and both normalized measure maps in the
"InfoFusion Blue to Red" preset; and fused_3d.png, the fused volume rendered through the
"Fusion Volume" representation (SPEC 8). That one needs an X display (ParaView renders
through X11 here): without DISPLAY it is skipped with a note; scripts/demo.sh runs this
under xvfb-run when there is no display.
"""
import argparse
import os
import sys

import numpy as np
from paraview import simple, servermanager
from vtkmodules.util import numpy_support

# The PNG writer of the tests' pictures (row 0 at the top).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Testing", "Python"))
import infofusion_images as images  # noqa: E402


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--plugin", required=True, help="path of the built InfoFusion.so")
    parser.add_argument("--output", required=True, help="folder for fused.vti and the PNGs")
    parser.add_argument("--a", help="model A (e.g. a CT): .nii, .nii.gz, .mha, .mhd, .nrrd or a DICOM folder")
    parser.add_argument("--b", help="model B (e.g. an MR), resampled onto A's grid if needed")
    parser.add_argument("--strategy", default=None, help="a strategy name, MCE ... EELTT, MI2 NMI2 MI3 NMI3 or AUTO (default: the filter's)")
    parser.add_argument("--bins", type=int, default=256)
    parser.add_argument("--collapse-max", type=float, default=1.0,
                        help="percent of each map's highest voxels collapsed to 1 (colour maps; default 1)")
    parser.add_argument("--dimensions", type=int, nargs=3, default=None,
                        help="phantom size when no --a/--b is given")
    parser.add_argument("--size-3d", type=int, nargs=2, default=[640, 640],
                        help="pixels of fused_3d.png (default 640 640)")
    return parser.parse_args()


def slice_of(image, name, k=None):
    """The middle axial slice (z) of a point array, as a 2D numpy array (y, x, comps)."""
    dims = image.GetDimensions()
    values = numpy_support.vtk_to_numpy(image.GetPointData().GetArray(name))
    comps = image.GetPointData().GetArray(name).GetNumberOfComponents()
    volume = values.reshape(dims[2], dims[1], dims[0], comps)
    return volume[dims[2] // 2 if k is None else k]


def grey(slice2d):
    finite = np.isfinite(slice2d)
    lo, hi = (np.min(slice2d[finite]), np.max(slice2d[finite])) if finite.any() else (0.0, 1.0)
    scaled = np.zeros(slice2d.shape, dtype=np.float64)
    if hi > lo:
        scaled[finite] = (slice2d[finite] - lo) / (hi - lo)
    rgb = np.repeat((scaled * 255).round().astype(np.uint8), 3, axis=-1)
    return rgb


def with_preset(slice2d, preset):
    """Maps [0,1] values through ParaView's colour map with the named preset."""
    lut = simple.GetColorTransferFunction("InfoFusionMapPreview")
    if not lut.ApplyPreset(preset, True):
        raise RuntimeError(f"preset {preset!r} is not registered (is the plugin loaded?)")
    lut.RescaleTransferFunction(0.0, 1.0)
    ctf = lut.GetClientSideObject()
    flat = slice2d.reshape(-1)
    rgb = np.zeros((flat.size, 3), dtype=np.uint8)
    colour = [0.0, 0.0, 0.0]
    for i, v in enumerate(flat):
        if np.isfinite(v):
            ctf.GetColor(float(v), colour)
        else:
            colour = list(lut.NanColor)
        rgb[i] = np.round(np.array(colour) * 255)
    return rgb.reshape(slice2d.shape[:-1] + (3,))


def write_png(rgb, path, zoom=3):
    """A slice's (y, x, 3) colours, each voxel zoom x zoom pixels, y = 0 at the bottom."""
    return images.write_png(np.repeat(np.repeat(rgb, zoom, axis=0), zoom, axis=1)[::-1], path)


def quantile(image, name, q):
    values = numpy_support.vtk_to_numpy(image.GetPointData().GetArray(name))
    values = values[np.isfinite(values)]
    return float(np.quantile(values, q)) if values.size else 0.0


def opacity_points(pairs):
    """ParaView's opacity points (x, y, midpoint, sharpness) from (x, y) pairs."""
    return [v for i in range(0, len(pairs), 2) for v in (pairs[i], pairs[i + 1], 0.5, 0.0)]


def render_fused_3d(fusion, fused, name_a, name_b, path, size, phantom):
    """The fused volume through the "Fusion Volume" representation, its top half cropped
    away (thesis section 3.6), seen from the front left, a little above. A and B each go
    through ParaView's transfer functions of its own array: on the phantom, CT bone ivory,
    MR CSF blue and the lesion yellow over a faint haze of the other tissues; on other
    data, ramps over the upper quantiles of each model."""
    view = simple.CreateView("RenderView")
    view.ViewSize = list(size)
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    rep = simple.Show(fusion, view)
    rep.SetRepresentationType("Fusion Volume")
    simple.ColorBy(rep, ("POINTS", name_a))  # A's transfer functions are its own array's
    rep.ScalarOpacityUnitDistance = min(fused.GetSpacing())
    lut_a = simple.GetColorTransferFunction(name_a)
    opacity_a = simple.GetOpacityTransferFunction(name_a)
    lut_b = simple.GetColorTransferFunction(name_b)
    opacity_b = simple.GetOpacityTransferFunction(name_b)
    for lut in (lut_a, lut_b):
        lut.AutomaticRescaleRangeMode = "Never"
    lo_a, hi_a = fused.GetPointData().GetArray(name_a).GetRange()
    lo_b, hi_b = fused.GetPointData().GetArray(name_b).GetRange()
    if phantom:  # CT in HU, MR-T1 with fat = 1 (Filters/Sources/Core/HeadPhantom.cxx)
        top_a, top_b = max(hi_a, 1101.0), max(hi_b, 1.01)
        lut_a.RGBPoints = [-1000.0, 0.0, 0.0, 0.0, 200.0, 0.55, 0.45, 0.35, 1100.0, 1.0, 0.97, 0.88,
                           top_a, 1.0, 1.0, 1.0]
        opacity_a.Points = opacity_points([min(lo_a, -1000.0), 0.0, 250.0, 0.0, 700.0, 0.2, 1100.0, 0.8,
                                           top_a, 0.8])
        lut_b.RGBPoints = [0.0, 0.0, 0.0, 0.0, 0.2, 0.15, 0.35, 1.0, 0.4, 1.0, 0.85, 0.1, 0.6, 0.75, 0.45, 0.4,
                           0.8, 0.95, 0.85, 0.75, top_b, 1.0, 0.9, 0.7]
        opacity_b.Points = opacity_points([min(lo_b, 0.0), 0.0, 0.13, 0.0, 0.2, 0.25, 0.27, 0.0, 0.36, 0.0,
                                           0.4, 0.5, 0.44, 0.0, 0.5, 0.002, 0.85, 0.002, 0.92, 0.006,
                                           top_b, 0.006])
    else:
        start_a, start_b = quantile(fused, name_a, 0.90), quantile(fused, name_b, 0.50)
        lut_a.ApplyPreset("Grayscale", True)
        lut_a.RescaleTransferFunction(start_a, hi_a)
        opacity_a.Points = opacity_points([lo_a, 0.0, start_a, 0.0, hi_a, 0.6])
        lut_b.ApplyPreset("Inferno (matplotlib)", True)
        lut_b.RescaleTransferFunction(start_b, hi_b)
        opacity_b.Points = opacity_points([lo_b, 0.0, start_b, 0.0, hi_b, 0.05])
    rep.LookupTableB = lut_b
    rep.ScalarOpacityFunctionB = opacity_b
    bounds = fused.GetBounds()
    rep.UseCropping = 1  # keep z below the middle: planes = origin + bounds * scale
    rep.CroppingOrigin = [0.0, 0.0, 0.5 * bounds[4]]
    rep.CroppingScale = [1.0, 1.0, 0.5]

    simple.Render(view)  # the first render resets the camera: place it after
    # Look at the kept box's centre from a distance proportional to the volume's size.
    centre = [0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.75 * bounds[4] + 0.25 * bounds[5]]
    diagonal = np.linalg.norm([bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]])
    direction = np.array([-208.0, 264.0, 136.0]) / np.linalg.norm([-208.0, 264.0, 136.0])
    view.CameraFocalPoint = centre
    view.CameraPosition = list(np.array(centre) + 1.4 * diagonal * direction)
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraViewAngle = 30.0
    simple.Render(view)
    simple.SaveScreenshot(path, view, ImageResolution=list(size), TransparentBackground=0)
    simple.Delete(rep)
    simple.Delete(view)
    return path


def main():
    args = parse_args()
    os.makedirs(args.output, exist_ok=True)
    simple.LoadPlugin(args.plugin, ns=globals())

    if bool(args.a) != bool(args.b):
        sys.exit("give both --a and --b, or neither (the phantom)")
    if args.a:
        source_a = simple.OpenDataFile(args.a)
        source_b = simple.OpenDataFile(args.b)
        if source_a is None or source_b is None:
            sys.exit(f"cannot open {args.a if source_a is None else args.b}")
        input_a, input_b = source_a, source_b
    else:
        phantom = MultimodalHeadPhantom()  # noqa: F821  (defined by LoadPlugin)
        if args.dimensions:
            phantom.Dimensions = args.dimensions
        input_a, input_b = simple.OutputPort(phantom, 0), simple.OutputPort(phantom, 1)

    # The figure shows both normalized maps, which AUTO's output carries only when asked.
    fusion = InformationFusion(InputA=input_a, InputB=input_b, OutputMeasureMaps="All")  # noqa: F821
    fusion.Bins = args.bins
    # A few rare intensities carry extreme measures; collapsing the top 1 % keeps the
    # colour-coded maps readable (thesis 3.5.2). MILTT's decision uses the raw maps.
    fusion.CollapseMaxA = args.collapse_max
    fusion.CollapseMaxB = args.collapse_max
    if args.strategy:
        fusion.Strategy = args.strategy
    fusion.UpdatePipeline()
    fused = servermanager.Fetch(fusion)
    if fused is None or fused.GetNumberOfPoints() == 0:
        sys.exit("the fusion produced no output (see the errors above)")
    strategy = fused.GetFieldData().GetAbstractArray("Strategy").GetValue(0)

    vti = os.path.join(args.output, "fused.vti")
    # Inline (base64) binary, not appended raw: Debian 12's expat (2.5.0+deb12u5, with
    # reparse deferral backported) makes ParaView 5.11 unable to read appended raw .vti back.
    simple.SaveData(vti, proxy=fusion, DataMode="Binary", CompressorType="ZLib")

    pd = fused.GetPointData()
    names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]
    normalized = [n for n in names if n.endswith("_Normalized")]
    field = fused.GetFieldData()
    name_a = field.GetAbstractArray("ArrayA").GetValue(0)
    name_b = field.GetAbstractArray("ArrayB").GetValue(0)
    written = [
        write_png(grey(slice_of(fused, name_a)), os.path.join(args.output, "slice_A.png")),
        write_png(grey(slice_of(fused, name_b)), os.path.join(args.output, "slice_B.png")),
        write_png(slice_of(fused, "FusedRedGreen"), os.path.join(args.output, "fused_redgreen.png")),
    ]
    for n in normalized:
        written.append(write_png(with_preset(slice_of(fused, n), "InfoFusion Blue to Red"),
                                 os.path.join(args.output, f"map_{n}.png")))
    if os.environ.get("DISPLAY"):
        written.append(render_fused_3d(fusion, fused, name_a, name_b,
                                       os.path.join(args.output, "fused_3d.png"), args.size_3d,
                                       phantom=not args.a))
    else:
        print("[infofusion] no X display (DISPLAY is unset): fused_3d.png skipped; "
              "run under xvfb-run -a (scripts/demo.sh does)")
    source = numpy_support.vtk_to_numpy(pd.GetArray("Source"))
    print(f"[infofusion] strategy {strategy}, {fused.GetNumberOfPoints()} voxels, "
          f"{100.0 * np.mean(source == 0):.1f}% from A ({name_a}), "
          f"{100.0 * np.mean(source == 1):.1f}% from B ({name_b})")
    print(f"[infofusion] wrote {vti}")
    for path in written:
        print(f"[infofusion] wrote {path}")


if __name__ == "__main__":
    main()

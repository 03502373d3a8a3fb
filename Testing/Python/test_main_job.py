"""The README's main job (scripts/fuse.py) on a small phantom writes the fused .vti,
the five PNG slice pictures and fused_3d.png (the Fusion Volume rendering), and the .vti
holds the fusion's arrays."""
import os
import shutil
import subprocess

import numpy as np

from vtkmodules.vtkIOXML import vtkXMLImageDataReader
from vtkmodules.vtkIOImage import vtkPNGReader

from infofusion_testing import Checker, parse_args

args = parse_args()
check = Checker()
for stale in os.listdir(args.output):  # a rerun must not see the last run's pictures
    os.remove(os.path.join(args.output, stale))
root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
command = [shutil.which("pvpython"), "--force-offscreen-rendering", os.path.join(root, "scripts", "fuse.py"),
           "--plugin", args.plugin, "--output", args.output, "--dimensions", "64", "64", "48", "--size-3d", "320", "320"]
if not os.environ.get("DISPLAY"):  # fused_3d.png needs X (scripts/demo.sh uses xvfb-run)
    command = [os.path.join(root, "Testing", "run-with-xvfb.sh")] + command
result = subprocess.run(command, capture_output=True, text=True, timeout=600)
print(result.stdout)
print(result.stderr)
check.check(result.returncode == 0, f"fuse.py exits 0 (got {result.returncode})")

vti = os.path.join(args.output, "fused.vti")
check.check(os.path.exists(vti), "fused.vti written")
if os.path.exists(vti):
    reader = vtkXMLImageDataReader()
    reader.SetFileName(vti)
    reader.Update()
    image = reader.GetOutput()
    check.check(image.GetDimensions() == (64, 64, 48), f"fused.vti has the phantom's grid {image.GetDimensions()}")
    for name in ("Fused", "Source", "FusedRedGreen", "CT", "MR_T1"):
        check.check(image.GetPointData().GetArray(name) is not None, f"fused.vti has {name}")

pngs = [f for f in os.listdir(args.output) if f.endswith(".png")]
for name in ("slice_A.png", "slice_B.png", "fused_redgreen.png", "fused_3d.png"):
    check.check(name in pngs, f"{name} written")
maps = [f for f in pngs if f.startswith("map_")]
check.check(len(maps) == 2, f"two measure-map pictures written: {maps}")
for name in pngs:
    png = vtkPNGReader()
    png.SetFileName(os.path.join(args.output, name))
    png.Update()
    dims = png.GetOutput().GetDimensions()
    scalars = png.GetOutput().GetPointData().GetScalars()
    spread = max(scalars.GetRange(c)[1] - scalars.GetRange(c)[0] for c in range(scalars.GetNumberOfComponents()))
    check.check(dims[0] >= 64 and dims[1] >= 64 and spread > 0, f"{name}: {dims[:2]} pixels, not blank")
    if name == "fused_3d.png":
        from vtkmodules.util import numpy_support
        pixels = numpy_support.vtk_to_numpy(scalars)[:, :3]
        covered = float((pixels.max(axis=1) > 8).mean())
        colours = len(np.unique(pixels, axis=0))
        check.check(dims[:2] == (320, 320), f"fused_3d.png has the asked size {dims[:2]}")
        check.check(0.05 < covered < 0.95 and colours > 100,
                    f"fused_3d.png shows the head: {100 * covered:.1f}% of pixels covered, {colours} colours")
check.close()

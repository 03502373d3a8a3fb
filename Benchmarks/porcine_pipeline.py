"""Issue 19: the whole pipeline on the porcine CT/T2 pair of two scanners, every default,
as a new user runs it: read both, register the T2 onto the CT, fuse (AUTO), first Fusion
Volume picture.

    pvpython --force-offscreen-rendering Benchmarks/porcine_pipeline.py \\
        --plugin <build>/lib/paraview-5.11/plugins/InfoFusion/InfoFusion.so \\
        [--data ../shared/data] [--picture porcine.png] [--threads 2]

Rendering needs an X display (Xvfb). Prints each step's seconds and the process's peak
resident memory (ru_maxrss) after it, then the fusion's figures: the foreground's share of
the grid, the share from B (the MR), bone (HU > 300) from the CT, soft tissue (-100 to 100
HU) from the MR and the air (HU < -500) in the foreground. The last line is the JSON.
"""
import argparse
import json
import os
import resource
import time

import numpy as np
from paraview import servermanager, simple
from vtkmodules.util import numpy_support

parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
parser.add_argument("--plugin", required=True)
parser.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                   "..", "..", "shared", "data"))
parser.add_argument("--picture", help="write the first Fusion Volume picture here (PNG)")
parser.add_argument("--threads", type=int, default=2)
args = parser.parse_args()
os.environ["INFOFUSION_NUM_THREADS"] = str(args.threads)
simple.LoadPlugin(args.plugin, ns=globals())

record = {}


def step(name, function):
    start = time.perf_counter()
    result = function()
    seconds = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    record[name] = {"seconds": round(seconds, 3), "peak_rss_mib": round(peak, 1)}
    print(f"[porcine] {name:<28s} {seconds:7.2f} s   peak RSS {peak:8.1f} MiB", flush=True)
    return result


ct = simple.OpenDataFile(os.path.join(args.data, "porcine_CT.nii.gz"))
mr = simple.OpenDataFile(os.path.join(args.data, "porcine_T2.nii.gz"))
step("read CT", ct.UpdatePipeline)
step("read T2", mr.UpdatePipeline)
registered = MultimodalRegistration(FixedImage=ct, MovingImage=mr)  # noqa: F821
step("register (defaults)", registered.UpdatePipeline)
fusion = InformationFusion(InputA=ct, InputB=registered, OutputSegmentation=1)  # noqa: F821
step("fuse (AUTO)", fusion.UpdatePipeline)

view = simple.CreateView("RenderView")
view.ViewSize = [512, 512]
view.OrientationAxesVisibility = 0


def first_picture():
    display = simple.Show(fusion, view)
    display.SetRepresentationType("Fusion Volume")
    simple.ResetCamera(view)
    simple.Render(view)


step("first Fusion Volume picture", first_picture)
if args.picture:
    simple.SaveScreenshot(args.picture, view, ImageResolution=[512, 512])

out = servermanager.Fetch(fusion)
points = out.GetPointData()
fields = out.GetFieldData()
ct_values = numpy_support.vtk_to_numpy(points.GetArray("porcine_CT")).astype(np.float64)
source = numpy_support.vtk_to_numpy(points.GetArray("Source"))
foreground = numpy_support.vtk_to_numpy(points.GetArray("Foreground")).astype(bool)
bone = foreground & (ct_values > 300)
soft = foreground & (ct_values >= -100) & (ct_values <= 100)
air = foreground & (ct_values < -500)
reg_out = servermanager.Fetch(registered)
record["registration metric"] = reg_out.GetFieldData().GetArray("MetricValue").GetTuple1(0)
record["foreground of the grid"] = round(float(foreground.mean()), 4)
record["from B"] = round(float(np.mean(source[foreground] == 1)), 4)
record["bone from CT"] = round(float(np.mean(source[bone] == 0)), 4)
record["soft tissue from MR"] = round(float(np.mean(source[soft] == 1)), 4)
record["air in the foreground"] = round(float(air.sum()) / float(foreground.sum()), 4)
record["ForegroundRule"] = fields.GetAbstractArray("ForegroundRule").GetValue(0)
for key in ("registration metric", "foreground of the grid", "from B", "bone from CT",
            "soft tissue from MR", "air in the foreground", "ForegroundRule"):
    print(f"[porcine] {key}: {record[key]}")
simple.Delete(view)
del view
print(json.dumps(record))

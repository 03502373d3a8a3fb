"""Run by `mpiexec -n N pvbatch` (Testing/Python/test_sources_mpi.py): the phantom, the
reader or the registration (--file fixed, --moving), written as a parallel .pvti. The script runs on rank 0 and the pipeline on every
rank, so each rank makes (and writes) only its own piece; the plugin comes from
PV_PLUGIN_PATH, so every rank has it."""
import argparse
import json
import os
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--source", choices=["phantom", "reader", "registration"], required=True)
parser.add_argument("--dimensions", type=int, nargs=3, default=[64, 48, 40])
parser.add_argument("--file", default="")
parser.add_argument("--moving", default="")
parser.add_argument("--sampling", type=float, default=10.0, help="registration's SamplingPercentage")
parser.add_argument("--output", required=True)
args = parser.parse_args()

from paraview import servermanager  # noqa: E402
from paraview.simple import *  # noqa: E402,F401,F403

ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
if args.source == "phantom":
    source = MultimodalHeadPhantom(Dimensions=args.dimensions)  # noqa: F405
    ports = [("CT", OutputPort(source, 0)), ("MR_T1", OutputPort(source, 1))]  # noqa: F405
elif args.source == "reader":
    source = OpenDataFile(args.file)  # noqa: F405
    if source is None:
        sys.exit(f"no reader for {args.file}")
    ports = [("image", source)]
else:
    fixed = OpenDataFile(args.file)  # noqa: F405
    moving = OpenDataFile(args.moving)  # noqa: F405
    # Parameters as test_sources_mpi.py's serial run.
    source = MultimodalRegistration(FixedImage=fixed, MovingImage=moving,  # noqa: F405
                                    Levels=2, Iterations=30,
                                    SamplingPercentage=args.sampling)
    ports = [("image", source)]
written = {}
for name, port in ports:
    path = os.path.join(args.output, f"{name}.pvti")
    SaveData(path, proxy=port, DataMode="Binary")  # noqa: F405
    written[name] = path
info = source.GetDataInformation()
with open(os.path.join(args.output, "written.json"), "w") as f:
    json.dump({"ranks": ranks, "files": written,
               "points": info.GetNumberOfPoints()}, f)
print(f"[sources_mpi_write] {ranks} ranks wrote {written}")

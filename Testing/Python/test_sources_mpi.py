"""Distributed sources (issue 6): `mpiexec -n N pvbatch` runs the phantom or the reader
on N ranks and writes a parallel .pvti (sources_mpi_write.py); this serial pvpython then
reads every piece and the assembled volume, and compares every point array, bit for bit,
with the same source run serially. Each piece must be exactly the extent VTK's extent
translator gives that rank (a rank may own nothing), and the run must finish in time."""
import glob
import json
import os
import shutil
import subprocess
import sys

import numpy as np

from infofusion_extents import compare_to_crop, digest, piece_extent, point_arrays
from infofusion_testing import Checker, load_plugin, parse_args, require_data


def extra(parser):
    parser.add_argument("--mpiexec", required=True)
    parser.add_argument("--pvbatch", required=True)
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--source", choices=["phantom", "reader", "registration"], required=True)
    parser.add_argument("--dimensions", type=int, nargs=3, default=[64, 48, 40])
    parser.add_argument("--file", default="", help="for --source reader (or the fixed image of "
                        "registration); 'tiny' writes a 2x2x2 .mha")
    parser.add_argument("--moving", default="", help="for --source registration")
    parser.add_argument("--timeout", type=int, default=300)
    parser.add_argument("--sampling", type=float, default=10.0,
                        help="registration's SamplingPercentage (-1: a refused input)")
    parser.add_argument("--expect-error", action="append", default=[],
                        help="the run must print this (and finish); nothing is compared")


args = parse_args(extra)
# --file and --moving name real volumes of ../shared/data (absolute paths), except "tiny".
require_data(args, *[f for f in (args.file, args.moving) if f and f != "tiny"])
simple = load_plugin(args, globals())
from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLPImageDataReader  # noqa: E402

check = Checker()
here = os.path.dirname(os.path.abspath(__file__))
out = os.path.join(args.output, "mpi")
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)

path = args.file
if args.source == "reader" and path == "tiny":
    # A 2x2x2 volume: with 3 ranks, VTK's translator gives ranks 1 and 2 nothing.
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkMetaImageWriter
    from vtkmodules.util import numpy_support

    image = vtkImageData()
    image.SetDimensions(2, 2, 2)
    values = numpy_support.numpy_to_vtk(np.arange(8, dtype=np.int16) * 7 - 20, deep=True)
    values.SetName("tiny")
    image.GetPointData().SetScalars(values)
    path = os.path.join(args.output, "tiny.mha")
    writer = vtkMetaImageWriter()
    writer.SetInputData(image)
    writer.SetFileName(path)
    writer.SetCompression(False)
    writer.Write()

command = ["timeout", str(args.timeout), args.mpiexec, "--allow-run-as-root", "--oversubscribe",
           "-n", str(args.ranks), args.pvbatch, os.path.join(here, "sources_mpi_write.py"),
           "--source", args.source, "--output", out,
           "--dimensions", *[str(d) for d in args.dimensions]]
if path:  # (pvbatch cannot take an empty argument)
    command += ["--file", path]
if args.moving:
    command += ["--moving", args.moving, "--sampling", str(args.sampling)]
# pvpython is itself an MPI singleton here: its Open MPI/PMIx variables would make the
# child mpiexec join this process's job instead of starting its own.
env = {k: v for k, v in os.environ.items()
       if not k.startswith(("OMPI_", "PMIX_", "OPAL_", "PMI_", "ORTE_"))}
env["PV_PLUGIN_PATH"] = os.path.dirname(args.plugin)
env["OMPI_MCA_rmaps_base_oversubscribe"] = "1"
print("running:", " ".join(command), flush=True)
run = subprocess.run(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                     text=True)
print(run.stdout)
if args.expect_error:
    # A refused input: every rank reports, none hangs or crashes.
    check.check(run.returncode != 124, "the distributed run with a bad input finished (no hang)")
    check.check("Segmentation" not in run.stdout and "SIGSEGV" not in run.stdout,
                "no crash with a bad input")
    for text in args.expect_error:
        check.check(text in run.stdout, f"the run printed '{text}'")
    check.close()
check.check(run.returncode == 0, f"mpiexec pvbatch exited with {run.returncode}"
            + (" (timed out: a hang?)" if run.returncode == 124 else ""))
check.check("ERROR" not in run.stdout, "no ERROR in the distributed run's output")
if run.returncode != 0:
    check.close()
with open(os.path.join(out, "written.json")) as f:
    written = json.load(f)
check.check(written["ranks"] == args.ranks, f"{written['ranks']} ranks, asked {args.ranks}")

# The same source, serially, in this process.
if args.source == "phantom":
    serial = MultimodalHeadPhantom(Dimensions=args.dimensions)  # noqa: F821
    serial_ports = {"CT": 0, "MR_T1": 1}
elif args.source == "reader":
    serial = simple.OpenDataFile(path)
    serial_ports = {"image": 0}
else:
    serial = MultimodalRegistration(FixedImage=simple.OpenDataFile(path),  # noqa: F821
                                    MovingImage=simple.OpenDataFile(args.moving),
                                    Levels=2, Iterations=30, SamplingPercentage=args.sampling)
    serial_ports = {"image": 0}
alg = serial.GetClientSideObject()

for name, port in serial_ports.items():
    alg.UpdateInformation()
    alg.Update(port)
    whole_image = alg.GetOutputDataObject(port)
    whole = list(whole_image.GetExtent())
    whole_arrays = point_arrays(whole_image)

    # The assembled volume.
    preader = vtkXMLPImageDataReader()
    preader.SetFileName(written["files"][name])
    preader.Update()
    assembled = preader.GetOutput()
    compare_to_crop(check, f"{name}: assembled .pvti", assembled, whole_arrays, whole, whole)
    for array, values in sorted(whole_arrays.items()):
        print(f"{name} {array}: serial sha256 {digest(values)[:16]}, "
              f"distributed {digest(point_arrays(assembled).get(array, np.zeros(0)))[:16]}")

    # Every piece: exactly the translator's extent for its rank, equal to the crop.
    stem = os.path.splitext(written["files"][name])[0]
    pieces = sorted(glob.glob(os.path.join(stem, "*.vti")) + glob.glob(stem + "_*.vti"))
    extents = []
    for rank in range(args.ranks):
        expected = piece_extent(rank, args.ranks, whole)
        extents.append(expected)
        empty = expected[1] < expected[0] or expected[3] < expected[2] or expected[5] < expected[4]
        matches = [p for p in pieces if p.endswith(f"_{rank}.vti")]
        if empty:
            # An empty piece may be written as an empty file or left out.
            for p in matches:
                r = vtkXMLImageDataReader()
                r.SetFileName(p)
                r.Update()
                check.check(r.GetOutput().GetNumberOfPoints() == 0,
                            f"{name}: rank {rank}'s piece is empty, as the translator says")
            continue
        check.check(len(matches) == 1, f"{name}: one piece file for rank {rank}: {matches} of {pieces}")
        if matches:
            r = vtkXMLImageDataReader()
            r.SetFileName(matches[0])
            r.Update()
            compare_to_crop(check, f"{name}: rank {rank}'s piece", r.GetOutput(), whole_arrays,
                            whole, expected)
            # The field data (the registration's transform, metric, ...) of every rank is
            # the serial run's, but for the orientation search's wall-clock cost.
            for f in range(whole_image.GetFieldData().GetNumberOfArrays()):
                ref = whole_image.GetFieldData().GetAbstractArray(f)
                if ref.GetName() == "OrientationSearchSeconds":
                    continue
                got = r.GetOutput().GetFieldData().GetAbstractArray(ref.GetName())
                same = got is not None and got.GetNumberOfValues() == ref.GetNumberOfValues() and all(
                    got.GetVariantValue(v) == ref.GetVariantValue(v)
                    for v in range(ref.GetNumberOfValues()))
                check.check(same, f"{name}: rank {rank}'s field data '{ref.GetName()}' is the serial "
                            f"run's")
                if ref.GetName() == "Transform" and got is not None:
                    print(f"rank {rank} Transform {got.GetTuple(0)}")
    print(f"{name}: whole {whole}, pieces by rank {extents}")

check.close()

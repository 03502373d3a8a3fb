"""Issue 19: the porcine CT/MR pair registered with every default, timed from the read.

    pvpython Benchmarks/registration_porcine.py --plugin <build>/lib/paraview-5.11/plugins/InfoFusion/InfoFusion.so
        [--data ../shared/data] [--ct porcine_CT.nii.gz] [--mr porcine_T2.nii.gz]
        [--threads 2] [--write registered.vti] [--reference]

Prints the seconds of each read and of the registration (MultimodalRegistration with all
defaults: CT fixed, MR moving), the process's peak resident memory (ru_maxrss) after each,
the metric, the orientation search's result and cost, the pyramid, any RegistrationWarning,
and the mean and largest distance of the result to the careful reference fit
(Testing/Data/Registration/porcine_reference.json) over the CT voxels above -500 HU (on a
lattice of about 2 M voxels). The
last line is the JSON of it all. --ct and --mr may name DICOM series folders (the
full-resolution MRI-DIR series); the reference then still applies (same physical space).

--reference remakes the reference fit instead, as its JSON says it was made: Initialization
Transform from the 180 degree turn about y between the images' robust centres, no search,
Levels 4, Iterations 1000, SamplingPercentage 100, MetricBins 64 (about 2.5 min), and prints
its matrix, its metric and its distance to the stored one.
"""
import argparse
import json
import os
import resource
import sys
import time

import numpy as np
from paraview import simple
from vtkmodules.util import numpy_support

HERE = os.path.dirname(os.path.abspath(__file__))
REFERENCE = os.path.join(HERE, "..", "Testing", "Data", "Registration", "porcine_reference.json")
# The robust centres the reference's start turns about (mm, LPS), from its JSON's recipe.
CT_CENTRE = np.array([-13.741, 7.965, -6.876])
MR_CENTRE = np.array([3.132, 22.992, -10.789])
REFERENCE_SETTINGS = dict(Initialization="Transform", OrientationSearch=0, Levels=4,
                          Iterations=1000, SamplingPercentage=100.0, MetricBins=64)


def peak_mib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def timed(label, function, record):
    start = time.perf_counter()
    result = function()
    seconds = time.perf_counter() - start
    record[label] = {"seconds": round(seconds, 2), "peak_rss_mib": round(peak_mib(), 1)}
    print(f"[registration] {label:<12s} {seconds:8.2f} s   peak RSS {peak_mib():8.1f} MiB", flush=True)
    return result


def distance_points(image):
    """Physical points (N x 3) of the fixed image's voxels above -500 HU, on a lattice of
    every s-th voxel along each axis (s: about 2 M lattice voxels at most)."""
    values = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars())
    nx, ny, nz = image.GetDimensions()
    s = max(1, int(np.ceil((nx * ny * nz / 2.0e6) ** (1.0 / 3.0))))
    k, j, i = np.nonzero(values.reshape(nz, ny, nx)[::s, ::s, ::s] > -500)
    index = np.stack([i, j, k], axis=1).astype(float) * s
    m = image.GetDirectionMatrix()
    direction = np.array([[m.GetElement(r, c) for c in range(3)] for r in range(3)])
    extent = image.GetExtent()
    index += np.array(extent[0::2], dtype=float)
    return np.asarray(image.GetOrigin()) + (index * np.asarray(image.GetSpacing())) @ direction.T


def distance(t, reference, points):
    d = np.linalg.norm(points @ (t[:3, :3] - reference[:3, :3]).T + (t[:3, 3] - reference[:3, 3]),
                       axis=1)
    return float(d.mean()), float(d.max())


def reference_start():
    """The 180 degree turn about y taking the CT's robust centre to the MR's."""
    turn = np.diag([-1.0, 1.0, -1.0])
    start = np.eye(4)
    start[:3, :3] = turn
    start[:3, 3] = MR_CENTRE - turn @ CT_CENTRE
    return start


def field(image, name):
    array = image.GetFieldData().GetAbstractArray(name)
    return array.GetValue(0) if hasattr(array, "GetValue") else array.GetTuple1(0)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
    parser.add_argument("--ct", default="porcine_CT.nii.gz")
    parser.add_argument("--mr", default="porcine_T2.nii.gz")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--write", help="save the registered MR (.vti)")
    parser.add_argument("--reference", action="store_true", help="remake the reference fit")
    args = parser.parse_args()
    os.environ["INFOFUSION_NUM_THREADS"] = str(args.threads)
    simple.LoadPlugin(args.plugin, ns=globals())
    record = {"ct": args.ct, "mr": args.mr, "threads": args.threads}
    with open(REFERENCE) as f:
        reference = np.array(json.load(f)["transform"]).reshape(4, 4)

    def read(name):
        reader = simple.OpenDataFile(os.path.join(args.data, name))
        reader.UpdatePipeline()
        return reader

    ct = timed("read CT", lambda: read(args.ct), record)
    mr = timed("read MR", lambda: read(args.mr), record)
    properties = {}
    if args.reference:
        properties = dict(REFERENCE_SETTINGS, InitialTransform=list(reference_start().ravel()))
    registration = MultimodalRegistration(FixedImage=ct, MovingImage=mr, **properties)  # noqa: F821
    timed("register", registration.UpdatePipeline, record)
    # The pipeline's own outputs (a builtin session), not copies: the peak memory stays the
    # registration's.
    output = registration.GetClientSideObject().GetOutputDataObject(0)
    transform = np.array(output.GetFieldData().GetArray("Transform").GetTuple(0)).reshape(4, 4)
    mean, largest = distance(transform, reference,
                             distance_points(ct.GetClientSideObject().GetOutputDataObject(0)))
    for name in ("MetricValue", "InitialMetricValue", "OrientationSearch", "OrientationSearchSeconds",
                 "OrientationSearchTurn", "Pyramid", "IterationsPerLevel", "RegistrationWarning"):
        record[name] = field(output, name)
        print(f"[registration] {name}: {record[name]}")
    record.update(distance_to_reference_mean_mm=round(mean, 3), distance_to_reference_max_mm=round(largest, 3),
                  transform=[float(v) for v in transform.ravel()], peak_rss_mib=round(peak_mib(), 1))
    print(f"[registration] distance to the reference fit: mean {mean:.3f} mm, max {largest:.3f} mm")
    if args.write:
        simple.SaveData(args.write, proxy=registration, DataMode="Binary", CompressorType="ZLib")
    print(json.dumps(record))
    return 0


if __name__ == "__main__":
    sys.exit(main())

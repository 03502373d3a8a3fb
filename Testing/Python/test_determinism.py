"""Determinism (issue 6, part 4): the SHA-256 of every output array of InformationFusion
(point arrays and field data) is the same at NumberOfThreads = 1 and 2 and over two runs,
for the 20 rule strategies (SPEC 6's 16 and SPEC 11's MI2 NMI2 MI3 NMI3) and AUTO, with the
default automatic foreground, on the
multimodal head phantom and on the stroke T1/FLAIR pair.

Each (threads, run) is a fresh filter (no measure cache carried over); within one filter
the strategies run in turn, as a user would switch them. Prints every hash compared.
"""
import hashlib
import os

import numpy as np

import infofusion_rules as rules
from infofusion_testing import Checker, check_same_hashes, fetch_image, load_plugin, parse_args

args = parse_args()
simple = load_plugin(args, globals())
check = Checker()


def array_hash(array):
    from vtkmodules.util import numpy_support

    digest = hashlib.sha256()
    digest.update(f"{array.GetName()}|{array.GetDataTypeAsString()}|"
                  f"{array.GetNumberOfComponents()}|{array.GetNumberOfTuples()}|".encode())
    if array.IsA("vtkDataArray"):
        digest.update(np.ascontiguousarray(numpy_support.vtk_to_numpy(array)).tobytes())
    else:  # vtkStringArray (Strategy, ArrayA, ArrayB)
        for i in range(array.GetNumberOfValues()):
            digest.update(array.GetValue(i).encode() + b"\0")
    return digest.hexdigest()


def output_hashes(image):
    """{'point:<name>' or 'field:<name>': sha256} for every array of the output."""
    hashes = {}
    for kind, data in (("point", image.GetPointData()), ("field", image.GetFieldData())):
        for i in range(data.GetNumberOfArrays()):
            array = data.GetAbstractArray(i)
            hashes[f"{kind}:{array.GetName()}"] = array_hash(array)
    digest = hashlib.sha256()
    digest.update(str(image.GetDimensions()).encode() + str(image.GetSpacing()).encode() +
                  str(image.GetOrigin()).encode())
    hashes["geometry"] = digest.hexdigest()
    return hashes


phantom = MultimodalHeadPhantom(Dimensions=[96, 96, 72])  # noqa: F821
datasets = {"phantom": (simple.OutputPort(phantom, 0), simple.OutputPort(phantom, 1))}
if check.has_data(args, "the stroke pair", "stroke_T1.nii.gz", "stroke_FLAIR.nii.gz"):
    datasets["stroke"] = (simple.OpenDataFile(os.path.join(args.data, "stroke_T1.nii.gz")),
                          simple.OpenDataFile(os.path.join(args.data, "stroke_FLAIR.nii.gz")))
settings = {"Bins": 256, "CollapseMinA": 5.0, "CollapseMaxA": 2.0, "CollapseMinB": 1.0,
            "CollapseMaxB": 10.0, "Threshold": 1.0, "AutomaticThreshold": 0}
runs = [(1, 0), (2, 0), (1, 1), (2, 1)]  # (NumberOfThreads, run)

compared = 0
for label, (a, b) in datasets.items():
    results = {}
    for threads, run in runs:
        fusion = InformationFusion(InputA=a, InputB=b, NumberOfThreads=threads,  # noqa: F821
                                   **settings)
        for strategy in rules.STRATEGIES + ["AUTO"]:
            fusion.Strategy = strategy
            fusion.ReferenceModel = "B" if strategy.endswith("LTT") else "A"
            results[(threads, run, strategy)] = output_hashes(fetch_image(fusion))
        simple.Delete(fusion)
    for strategy in rules.STRATEGIES + ["AUTO"]:
        first = results[(1, 0, strategy)]
        check.check(len(first) >= 8, f"{label} {strategy}: only {len(first)} arrays hashed")
        for threads, run in runs[1:]:
            compared += check_same_hashes(check, f"{label} {strategy}", results[(threads, run, strategy)],
                                          first, f"{threads} threads, run {run}", "1 thread, run 0")
        print(f"{label} {strategy}: {len(first)} arrays, identical over "
              f"{', '.join(f'{t} thread(s) run {r}' for t, r in runs)}")
        for name in sorted(first):
            print(f"    {first[name][:16]}  {name}")

print(f"{compared} hash comparisons")
check.close()

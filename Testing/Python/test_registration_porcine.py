"""A real CT/MR pair from two scanners with every default (issue 19): fixed = porcine_CT
(feet-first), moving = porcine_T2 (head-first, so turned about 180 degrees about y in
patient coordinates). The result must lie within 3 mm mean of the careful reference fit
(Testing/Data/Registration/porcine_reference.json) over the CT voxels above -500 HU, the
orientation search must have turned the MR by 180 degrees, and nothing may be doubtful.
Then the start a user knows (Initialization 'Transform', InitialTransform = the reference)
must skip the search and stay at the reference, and the output's Transform given back as
InitialTransform must give the same result again. The time is printed, not asserted
(Benchmarks/registration_porcine.py measures it)."""
import json
import os

import numpy as np

from infofusion_registration import apply, register, start_pair_test

args, simple, check, (ct_reader, ct), (mr_reader, _) = start_pair_test(
    globals(), "porcine_CT.nii.gz", "porcine_T2.nii.gz")
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Data", "Registration",
                       "porcine_reference.json")) as f:
    reference = np.array(json.load(f)["transform"]).reshape(4, 4)
points = ct.points(ct.values > -500)[::7]
print(f"{len(points)} distance points (every 7th CT voxel above -500 HU)")


def field(output, name):
    array = output.GetFieldData().GetAbstractArray(name)
    assert array is not None, f"no field data {name}"
    return array.GetValue(0) if hasattr(array, "GetValue") else array.GetTuple1(0)


def distance(estimated):
    d = np.linalg.norm(apply(estimated, points) - apply(reference, points), axis=1)
    return d.mean(), d.max()


def run(label, **properties):
    _, output, estimated, seconds = register(MultimodalRegistration, ct_reader, mr_reader,  # noqa: F821
                                             **properties)
    mean, largest = distance(estimated)
    print(f"{label}: {seconds:.1f} s; metric {field(output, 'MetricValue'):.5f} (start "
          f"{field(output, 'InitialMetricValue'):.5f}); distance to the reference mean {mean:.3f} mm, "
          f"max {largest:.3f} mm\n  search: {field(output, 'OrientationSearch')}\n  pyramid: "
          f"{field(output, 'Pyramid')}; iterations {field(output, 'IterationsPerLevel')}\n  warning: "
          f"{field(output, 'RegistrationWarning')!r}")
    check.check(tuple(output.GetDimensions()) == ct.dims, f"{label}: output is not on the CT grid")
    return output, estimated, mean


output, default, mean = run("defaults")
check.check(mean <= 3.0, f"defaults: mean distance to the reference {mean:.3f} mm > 3 mm")
check.check(field(output, "OrientationSearch").startswith("turned the moving image 180 deg"),
            "defaults: the orientation search did not turn the MR by 180 degrees")
check.check(abs(field(output, "OrientationSearchTurn") - 180.0) < 1e-9, "defaults: OrientationSearchTurn is not 180")
check.check(field(output, "OrientationSearchSeconds") > 0.0, "defaults: the search's cost is not reported")
check.check(field(output, "RegistrationWarning") == "", "defaults: the result is called doubtful")
check.check(field(output, "MetricValue") < field(output, "InitialMetricValue"),
            "defaults: the metric is not better than the initialization's")

output, known, mean = run("Initialization Transform = the reference", Initialization="Transform",
                          InitialTransform=list(reference.ravel()))
check.check(field(output, "OrientationSearch").startswith("skipped"), "Transform: the search was not skipped")
check.check(field(output, "Initialization") == "Transform", "Transform: Initialization field is not Transform")
check.check(mean <= 1.0, f"Transform: {mean:.3f} mm from the reference it started at (> 1 mm)")

output, again, _ = run("Initialization Transform = the defaults' result", Initialization="Transform",
                       InitialTransform=list(default.ravel()))
moved = np.linalg.norm(apply(again, points) - apply(default, points), axis=1).mean()
print(f"given back: {moved:.3f} mm mean from the defaults' result")
check.check(moved <= 1.0, f"the defaults' result given back moved {moved:.3f} mm (> 1 mm)")
check.close()

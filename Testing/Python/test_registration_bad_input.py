"""Bad inputs to MultimodalRegistration: a clear error message, no output, no crash."""
import numpy as np

from infofusion_testing import (Checker, expect_error, fetch_image, image_source, load_plugin,
                                parse_args)

args = parse_args()
simple = load_plugin(args, globals())
check = Checker()

rng = np.random.default_rng(3)
dims = (24, 20, 16)


def blob(dims, centre_shift=0.0):
    nx, ny, nz = dims
    z, y, x = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    r2 = ((x - nx / 2 - centre_shift) ** 2 + (y - ny / 2) ** 2 + (z - nz / 2) ** 2)
    return (100 * np.exp(-r2 / 40.0) + rng.normal(scale=1.0, size=r2.shape)).astype(np.float32)


fixed = image_source(blob(dims), dims, name="fixed")
moving = image_source(blob(dims, 1.5), dims, name="moving")


R = MultimodalRegistration  # noqa: F821 (LoadPlugin put it in globals)
fast = dict(Levels=1, Iterations=5, SamplingPercentage=50.0)

far = image_source(blob(dims), dims, origin=(1000.0, 0.0, 0.0), name="far")
expect_error(check, lambda: R(FixedImage=fixed, MovingImage=far, Initialization="None", **fast),
             "do not overlap", "no overlap after initialization")
flat = image_source(rng.normal(size=(1, 20, 24)).astype(np.float32), (24, 20, 1), name="slice")
expect_error(check, lambda: R(FixedImage=fixed, MovingImage=flat, **fast), "3-D volume", "2-D moving image")
expect_error(check, lambda: R(FixedImage=flat, MovingImage=moving, **fast), "3-D volume", "2-D fixed image")
empty = image_source(None, (0, 0, 0))
expect_error(check, lambda: R(FixedImage=fixed, MovingImage=empty, **fast), "empty", "empty moving image")
expect_error(check, lambda: R(FixedImage=empty, MovingImage=moving, **fast), "empty", "empty fixed image")
constant = image_source(np.full(dims[::-1], 7.0, dtype=np.float32), dims, name="constant")
expect_error(check, lambda: R(FixedImage=fixed, MovingImage=constant, **fast), "constant",
             "constant moving image")
nan = image_source(np.full(dims[::-1], np.nan, dtype=np.float32), dims, name="nan")
expect_error(check, lambda: R(FixedImage=fixed, MovingImage=nan, **fast), "no finite voxel",
             "all-NaN moving image")
vector = image_source(rng.normal(size=(int(np.prod(dims)), 3)), dims, name="vec", components=3)
expect_error(check, lambda: R(FixedImage=fixed, MovingImage=vector, **fast), "components",
             "3-component moving image")
expect_error(check, lambda: R(FixedImage=fixed, MovingImage=moving, Levels=1, Iterations=5,
                       SamplingPercentage=-1.0), "SamplingPercentage = -1 is outside",
             "SamplingPercentage = -1")
# Initialization 'Transform': InitialTransform must be affine, invertible, and rigid for Rigid.
shift = [1, 0, 0, 1.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
scaled = [1.2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
mirrored = [-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
expect_error(check, lambda: R(FixedImage=fixed, MovingImage=moving, Initialization="Transform",
                              InitialTransform=scaled, **fast),
             "InitialTransform is not a rotation and a translation (its 3x3 part is scaled or sheared)",
             "a scaled InitialTransform for Rigid")
expect_error(check, lambda: R(FixedImage=fixed, MovingImage=moving, Initialization="Transform",
                              InitialTransform=mirrored, **fast), "part is a reflection",
             "a mirroring InitialTransform for Rigid")
expect_error(check, lambda: R(FixedImage=fixed, MovingImage=moving, Initialization="Transform",
                              InitialTransform=shift[:12] + [0, 0, 1, 1], **fast), "last row is not 0 0 0 1",
             "an InitialTransform whose last row is not 0 0 0 1")
expect_error(check, lambda: R(FixedImage=fixed, MovingImage=moving, Initialization="Transform",
                              TransformType="Affine", InitialTransform=[0.0] * 15 + [1.0], **fast),
             "InitialTransform is singular", "a singular InitialTransform")
expect_error(check, lambda: R(FixedImage=fixed, MovingImage=moving, Initialization="Transform",
                              InitialTransform=[1, 0, 0, 1000, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], **fast),
             "do not overlap", "an InitialTransform that maps the fixed image off the moving one")
expect_error(check, lambda: R(FixedImage=fixed), "connections", "moving image missing")

# And the good pair still registers after all that.
good = R(FixedImage=fixed, MovingImage=moving, Levels=2, Iterations=20, SamplingPercentage=50.0)
output = fetch_image(good)
check.check(output.GetNumberOfPoints() == int(np.prod(dims)), "the good pair gives no output")
transform = np.array(output.GetFieldData().GetArray("Transform").GetTuple(0)).reshape(4, 4)
print("good pair transform:", np.round(transform, 3).tolist())
check.check(abs(transform[0, 3] - 1.5) < 0.5, f"the 1.5 voxel shift along x was not found: {transform[0, 3]}")
# The same pair from the known start: Rigid recovers the shift; Affine, stopped after one
# iteration, is still within a step (1 mm) of the start it was given (an affine fit of a
# round blob is free to trade scale for shift, so its optimum is not what this pair tests).
for kind, properties in (("Rigid", dict(Levels=2, Iterations=20)), ("Affine", dict(Levels=1, Iterations=1))):
    given = fetch_image(R(FixedImage=fixed, MovingImage=moving, Initialization="Transform", TransformType=kind,
                          InitialTransform=shift, SamplingPercentage=50.0, **properties))
    matrix = np.array(given.GetFieldData().GetArray("Transform").GetTuple(0)).reshape(4, 4)
    print(f"good pair from InitialTransform ({kind}):", np.round(matrix, 3).tolist())
    check.check(given.GetFieldData().GetAbstractArray("OrientationSearch").GetValue(0).startswith("skipped"),
                f"{kind} from InitialTransform: the orientation search was not skipped")
    check.check(abs(matrix[0, 3] - 1.5) < (0.5 if kind == "Rigid" else 1.0),
                f"{kind} from InitialTransform: shift {matrix[0, 3]}")
accepted = fetch_image(R(FixedImage=fixed, MovingImage=moving, Initialization="Transform", TransformType="Affine",
                         InitialTransform=scaled, Levels=1, Iterations=5, SamplingPercentage=50.0))
check.check(accepted.GetNumberOfPoints() == int(np.prod(dims)), "Affine refused a scaled InitialTransform")
check.close()

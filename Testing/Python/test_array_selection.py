"""Issue 13: the filters choose their input arrays by VTK's idiom (SetInputArrayToProcess /
GetInputArrayToProcess), and the pvpython contract is unchanged (SPEC section 10): ArrayA='x',
an empty string for the active scalars, the array chooser's list and default, a clear error
for a wrong name; the properties set the VTK objects' input-array information, and named
arrays on both inputs neither crash ParaView's post filters nor defeat the measure cache.
(TestFusionFilters sets SetInputArrayToProcess directly, outside ParaView.)"""
import numpy as np

from infofusion_testing import (Checker, expect_error, fetch_image, load_plugin, parse_args,
                                point_array)

from vtkmodules.vtkCommonDataModel import vtkDataObject
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm

args = parse_args()
simple = load_plugin(args, globals())
check = Checker()

DIMS = (20, 18, 16)
POINTS = 0  # vtkDataObject.FIELD_ASSOCIATION_POINTS


def source(arrays, active):
    """A pipeline source of one image holding `arrays` ({name: values}), `active` the
    active scalars."""
    from paraview import servermanager
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData

    image = vtkImageData()
    image.SetDimensions(*DIMS)
    for name, values in arrays.items():
        array = numpy_support.numpy_to_vtk(np.ascontiguousarray(values), deep=True)
        array.SetName(name)
        if name == active:
            image.GetPointData().SetScalars(array)
        else:
            image.GetPointData().AddArray(array)
    producer = servermanager.sources.PVTrivialProducer()
    producer.GetClientSideObject().SetOutput(image)
    producer.UpdatePipeline()
    return producer


z, y, x = np.meshgrid(*(np.arange(n, dtype=np.float64) for n in DIMS[::-1]), indexing="ij")
blob = np.exp(-((x - 9.5) ** 2 + (y - 8.5) ** 2 + (z - 7.5) ** 2) / 30.0)
ball = np.exp(-((x - 10.0) ** 2 + (y - 8.0) ** 2 + (z - 8.0) ** 2) / 12.0)
values = {
    "CT": (100 * blob + 3 * np.sin(x)).astype(np.float32).ravel(),
    "CT2": (50 * ball + 2 * np.cos(0.5 * y)).astype(np.float32).ravel(),
    "rgb": np.stack([blob.ravel()] * 3, axis=1).astype(np.float32),
}
a = source(values, "CT")
b = source({"MR": (1 - blob + 0.1 * np.cos(z)).astype(np.float32).ravel(),
            "MR2": (ball * ball + 0.05 * np.sin(y)).astype(np.float32).ravel()}, "MR")


def field_string(image, name):
    array = image.GetFieldData().GetAbstractArray(name)
    return array.GetValue(0) if array is not None else None


def same(x, y):
    return x.shape == y.shape and np.array_equal(x, y, equal_nan=True)


def chooser(proxy, name):
    """The array chooser's list (the property's ArrayListDomain, as the GUI shows it)."""
    domain = proxy.GetProperty(name).FindDomain("vtkSMArrayListDomain")
    return sorted(domain.GetString(i) for i in range(domain.GetNumberOfStrings()))


# The two-model filters: the string properties and SetInputArrayToProcess.
for filter_name in ("InformationFusion", "InformationMeasures"):
    make = globals()[filter_name]
    out_array = "Fused" if filter_name == "InformationFusion" else "MI_A"
    default = make(InputA=a, InputB=b)
    check.check(chooser(default, "ArrayA") == ["CT", "CT2"],
                f"{filter_name}: the Array A chooser lists the scalar point arrays of A "
                f"(not 'rgb'): {chooser(default, 'ArrayA')}")
    check.check(chooser(default, "ArrayB") == ["MR", "MR2"],
                f"{filter_name}: the Array B chooser lists B's: {chooser(default, 'ArrayB')}")
    check.check(default.ArrayA == "CT" and default.ArrayB == "MR",
                f"{filter_name}: the choosers default to the active scalars "
                f"({default.ArrayA!r}, {default.ArrayB!r})")
    base = fetch_image(default)

    named = make(InputA=a, InputB=b, ArrayA="CT2", ArrayB="MR2")
    by_name = fetch_image(named)
    check.check(field_string(by_name, "ArrayA") == "CT2" and field_string(by_name, "ArrayB") == "MR2",
                f"{filter_name}: ArrayA='CT2', ArrayB='MR2' are used "
                f"({field_string(by_name, 'ArrayA')}, {field_string(by_name, 'ArrayB')})")
    check.check(not same(point_array(by_name, out_array), point_array(base, out_array)),
                f"{filter_name}: the other arrays give another {out_array}")

    # The properties set the VTK object's input-array information (builtin session; the plugin's
    # classes are not Python-wrapped, vtkAlgorithm's methods are): index 0
    # names A's array on port 0, index 1 B's on port 1.
    algorithm = named.GetClientSideObject()
    infos = [algorithm.GetInputArrayInformation(i) for i in (0, 1)]
    check.check([info.Get(vtkDataObject.FIELD_NAME()) for info in infos] == ["CT2", "MR2"]
                and [info.Get(vtkAlgorithm.INPUT_PORT()) for info in infos] == [0, 1]
                and [info.Get(vtkDataObject.FIELD_ASSOCIATION()) for info in infos] == [POINTS] * 2,
                f"{filter_name}: ArrayA/ArrayB are the input-array information "
                f"{[info.Get(vtkDataObject.FIELD_NAME()) for info in infos]}")
    if filter_name == "InformationFusion":
        # Named arrays on both inputs (the choosers always name them) keep the measure cache:
        # a decision-only change recomputes nothing.
        named.Strategy = "MCE"
        fetch_image(named)
        named.Strategy = "MMI"
        check.check(fetch_image(named).GetFieldData().GetArray("MeasureCacheHit").GetValue(0) == 1,
                    f"{filter_name}: with ArrayA and ArrayB named, a Strategy change hits the cache")

    # An empty string: the active scalars, as the default.
    empty = fetch_image(make(InputA=a, InputB=b, ArrayA="", ArrayB=""))
    check.check(field_string(empty, "ArrayA") == "CT" and field_string(empty, "ArrayB") == "MR",
                f"{filter_name}: ArrayA='' takes the active scalars ({field_string(empty, 'ArrayA')})")
    check.check(same(point_array(empty, out_array), point_array(base, out_array)),
                f"{filter_name}: ArrayA='' gives the default output")
    # Back to a name on the same filter, then to '' again.
    named.ArrayA = ""
    check.check(field_string(fetch_image(named), "ArrayA") == "CT",
                f"{filter_name}: ArrayA set back to '' takes the active scalars again")

    expect_error(check, lambda: make(InputA=a, InputB=b, ArrayA="nope"),
                 "Input A has no point array named 'nope'", f"{filter_name}, ArrayA='nope'")
    expect_error(check, lambda: make(InputA=a, InputB=b, ArrayB="CT"),
                 "Input B has no point array named 'CT'", f"{filter_name}, ArrayB='CT'")
    expect_error(check, lambda: make(InputA=a, InputB=b, ArrayA="rgb"),
                 "Input A's array 'rgb' has 3 components", f"{filter_name}, ArrayA='rgb'")

# IntensityQuantization's Array.
quantized = fetch_image(IntensityQuantization(Input=a, Array="CT2", Bins=32))  # noqa: F821
check.check(quantized.GetPointData().GetScalars().GetName() == "CT2_Bins",
            "IntensityQuantization: Array='CT2' gives CT2_Bins")
default = fetch_image(IntensityQuantization(Input=a, Array="", Bins=32))  # noqa: F821
check.check(default.GetPointData().GetScalars().GetName() == "CT_Bins",
            "IntensityQuantization: Array='' takes the active scalars (CT_Bins)")
expect_error(check, lambda: IntensityQuantization(Input=a, Array="nope"),  # noqa: F821
             "The input has no point array named 'nope'", "IntensityQuantization, Array='nope'")

# MultimodalRegistration's FixedArray and MovingArray (a short run on the small volumes).
settings = dict(Levels=1, Iterations=20)
registration = MultimodalRegistration(FixedImage=a, MovingImage=b,  # noqa: F821
                                      FixedArray="CT2", MovingArray="MR2", **settings)
check.check(chooser(registration, "MovingArray") == ["MR", "MR2"],
            f"MultimodalRegistration: the Moving Array chooser lists {chooser(registration, 'MovingArray')}")
registered = fetch_image(registration)
check.check(registered.GetPointData().GetArray("MR2") is not None,
            "MultimodalRegistration: MovingArray='MR2' is resampled (the output array is MR2)")
info = registration.GetClientSideObject().GetInputArrayInformation(1)
check.check(info.Get(vtkDataObject.FIELD_NAME()) == "MR2" and info.Get(vtkAlgorithm.INPUT_PORT()) == 1,
            "MultimodalRegistration: MovingArray is input array 1, on port 1")
default = fetch_image(MultimodalRegistration(FixedImage=a, MovingImage=b, FixedArray="",  # noqa: F821
                                             MovingArray="", **settings))
check.check(default.GetPointData().GetArray("MR") is not None,
            "MultimodalRegistration: MovingArray='' takes the active scalars (MR)")
expect_error(check, lambda: MultimodalRegistration(FixedImage=a, MovingImage=b,  # noqa: F821
                                                   MovingArray="nope", **settings),
             "The moving image has no point array named 'nope'", "MultimodalRegistration, MovingArray='nope'")
expect_error(check, lambda: MultimodalRegistration(FixedImage=a, MovingImage=b,  # noqa: F821
                                                   FixedArray="rgb", **settings),
             "components", "MultimodalRegistration, FixedArray='rgb'")

check.close()

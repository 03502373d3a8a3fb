"""The multimodal head phantom source from pvpython: ports, arrays, grid, determinism, and
refusal of bad parameters without a crash (SPEC sections 9 and 10)."""
import numpy as np

from infofusion_testing import Checker, MessageCapture, load_plugin, parse_args, point_array

args = parse_args()
simple = load_plugin(args, globals())
from paraview import servermanager  # noqa: E402  (after the plugin is loaded)

check = Checker()
DIMS = [64, 64, 48]
# Pure-voxel values of Filters/Sources/Core/HeadPhantom.cxx's table, by label.
CT_TABLE = {1: 50.0, 2: -100.0, 3: 1100.0, 4: -1000.0, 5: 7.5, 6: 40.0, 7: 25.0, 8: 34.0}
MR_TABLE = {1: 0.9, 2: 1.0, 5: 0.2, 6: 0.6, 7: 0.8, 8: 0.4}


def fetch_port(proxy, port):
    proxy.UpdatePipeline()
    return servermanager.Fetch(proxy, idx=port)


def arrays_of(image):
    pd = image.GetPointData()
    return sorted(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()))


phantom = MultimodalHeadPhantom(Dimensions=DIMS)  # noqa: F821
sm = phantom.SMProxy
check.check(sm.GetNumberOfOutputPorts() == 2, "two output ports")
check.check(sm.GetOutputPortName(0) == "CT" and sm.GetOutputPortName(1) == "MR_T1",
            f"ports are named CT and MR_T1: {sm.GetOutputPortName(0)}, {sm.GetOutputPortName(1)}")
check.check(simple.OutputPort(phantom, "MR_T1") is not None, "OutputPort(phantom, 'MR_T1') works")

ct_image = fetch_port(phantom, 0)
mr_image = fetch_port(phantom, 1)
for name, image, scalars in (("port 0", ct_image, "CT"), ("port 1", mr_image, "MR_T1")):
    check.check(list(image.GetDimensions()) == DIMS, f"{name}: dimensions {image.GetDimensions()}")
    check.check(np.allclose(image.GetSpacing(), [1.5, 1.5, 1.5]), f"{name}: spacing {image.GetSpacing()}")
    centre = np.array(image.GetOrigin()) + 0.5 * (np.array(DIMS) - 1) * np.array(image.GetSpacing())
    check.check(np.allclose(centre, 0.0), f"{name}: the grid is centred on the origin ({centre})")
    check.check(arrays_of(image) == sorted([scalars, "Label", "LabelFraction"]),
                f"{name}: arrays {arrays_of(image)}")
    active = image.GetPointData().GetScalars()
    check.check(active is not None and active.GetName() == scalars, f"{name}: {scalars} is the active scalars")
    check.check(image.GetPointData().GetArray(scalars).GetDataTypeAsString() == "float",
                f"{name}: {scalars} is float32")
    check.check(image.GetPointData().GetArray("Label").GetDataTypeAsString() == "unsigned char",
                f"{name}: Label is uint8")

ct = point_array(ct_image, "CT")
mr = point_array(mr_image, "MR_T1")
label = point_array(ct_image, "Label")
fraction = point_array(ct_image, "LabelFraction")
check.check(np.array_equal(label, point_array(mr_image, "Label")), "both ports carry the same Label")
present = sorted(set(np.unique(label).tolist()))
check.check(present == list(range(9)), f"all nine labels present at 64x64x48: {present}")
for value in range(9):
    print(f"label {value}: {int(np.sum(label == value))} voxels")
check.check(ct.min() >= -1024 and ct.max() <= 3071, f"CT in [-1024, 3071] HU: {ct.min()}..{ct.max()}")
check.check(mr.min() >= 0.0 and mr.max() < 1.3, f"MR_T1 is a magnitude image: {mr.min()}..{mr.max()}")
check.check(0.0 < fraction.min() and fraction.max() == 1.0, "LabelFraction in (0, 1]")
pure = fraction == 1.0
for value, expected in CT_TABLE.items():
    mean = float(np.mean(ct[pure & (label == value)]))
    check.check(abs(mean - expected) < 3.0, f"CT mean of pure label {value}: {mean:.2f} HU, table {expected}")
for value, expected in MR_TABLE.items():
    mean = float(np.mean(mr[pure & (label == value)]))
    check.check(abs(mean - expected) < 0.01, f"MR mean of pure label {value}: {mean:.3f}, table {expected}")

# The noise depends on the seed only, not on the thread count.
phantom.NumberOfThreads = 1
one_thread = point_array(fetch_port(phantom, 0), "CT")
phantom.NumberOfThreads = 3
three_threads = point_array(fetch_port(phantom, 0), "CT")
check.check(np.array_equal(one_thread, three_threads) and np.array_equal(one_thread, ct),
            "CT is bit-identical on 1 and 3 threads")
phantom.Seed = 2
other_seed_ct = point_array(fetch_port(phantom, 0), "CT")
other_seed_mr = point_array(fetch_port(phantom, 1), "MR_T1")
check.check(np.mean(other_seed_ct != ct) > 0.99 and np.mean(other_seed_mr != mr) > 0.99,
            "another seed changes the noise")
check.check(np.array_equal(point_array(fetch_port(phantom, 0), "Label"), label),
            "another seed keeps the labels")
phantom.Seed = 1
phantom.CTNoise = 0.0
phantom.MRNoise = 0.0
clean = point_array(fetch_port(phantom, 0), "CT")
check.check(np.all(clean[pure] == np.vectorize(lambda v: np.float32(CT_TABLE.get(v, -1000.0)))(label[pure])),
            "without noise, pure voxels hold the table's HU")
phantom.CTNoise = 6.0
phantom.MRNoise = 0.02


def expect_refusal(change, expected, what):
    """Sets bad properties on a fresh phantom, updates it, and wants an error and no data."""
    bad = MultimodalHeadPhantom(Dimensions=DIMS)  # noqa: F821
    with MessageCapture() as capture:
        change(bad)
        try:
            bad.UpdatePipeline()
        except Exception as error:  # a pvpython-side refusal is fine too
            capture.python_error = str(error)
        points = bad.GetDataInformation(0).GetNumberOfPoints()
    text = capture.output + getattr(capture, "python_error", "")
    check.check(expected.lower() in text.lower(), f"{what}: error mentions {expected!r}: {text.strip()[:300]!r}")
    check.check(points == 0, f"{what}: no output ({points} points)")
    simple.Delete(bad)


expect_refusal(lambda p: setattr(p, "Dimensions", [2, 64, 48]), "Dimensions 2 x 64 x 48 refused",
               "Dimensions [2, 64, 48]")
expect_refusal(lambda p: setattr(p, "Dimensions", [64, 0, 48]), "refused", "Dimensions [64, 0, 48]")
expect_refusal(lambda p: setattr(p, "Dimensions", [2048, 2048, 2048]), "over the limit",
               "Dimensions [2048, 2048, 2048]")
expect_refusal(lambda p: setattr(p, "Spacing", [1.5, -1.0, 1.5]), "Spacing must be positive",
               "Spacing [1.5, -1, 1.5]")

# After a refusal the same source recovers once the value is fixed.
with MessageCapture():
    phantom.Dimensions = [1, 1, 1]
    phantom.UpdatePipeline()
phantom.Dimensions = [16, 16, 12]
check.check(list(fetch_port(phantom, 1).GetDimensions()) == [16, 16, 12], "a fixed Dimensions runs again")

check.close()

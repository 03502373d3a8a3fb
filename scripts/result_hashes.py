"""SHA-256 of every result InfoFusion produces, for checking that a refactoring changes
nothing (issue 13, part 5). Prints sorted "key sha256" lines:

  phantom/<port>/point/<array>            the MultimodalHeadPhantom's outputs
  phantom/<strategy>/point|field/<array>  InformationFusion on the phantom (A = CT, B = MR-T1)
  stroke/reader/<T1|FLAIR>/point/<array>  the medical image reader's outputs
  stroke/<strategy>/point|field/<array>   InformationFusion on stroke_T1 (A) / stroke_FLAIR (B)
  registration/point|field/<array>        MultimodalRegistration of FLAIR onto T1 (short run)
  render/<image>/threads<n>               a "Fusion Volume" screenshot's pixels, 1 and 2 threads
  .../geometry                            dimensions, spacing, origin (and direction)

Every property a later change might give another default is set explicitly; properties
that do not exist (yet) are skipped, so the script works before and after such changes.

    xvfb-run -a pvpython --force-offscreen-rendering scripts/result_hashes.py \
        --plugin build/lib/paraview-5.11/plugins/InfoFusion/InfoFusion.so [--data ../shared/data]
"""
import argparse
import hashlib
import os
import sys
import tempfile

import numpy as np

STRATEGIES = ("MCE NMCE MMI NMMI MER NMER MEE NMEE "
              "CEMTT CELTT MIMTT MILTT ERMTT ERLTT EEMTT EELTT").split()

parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
parser.add_argument("--plugin", required=True, help="the built InfoFusion.so")
parser.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                   "..", "..", "shared", "data"),
                    help="folder with stroke_T1.nii.gz and stroke_FLAIR.nii.gz")
parser.add_argument("--output", help="write the lines here too")
parser.add_argument("--skip-render", action="store_true", help="no Fusion Volume screenshots")
args = parser.parse_args()

# The filters' results are identical for any thread count; fix it anyway.
os.environ["INFOFUSION_NUM_THREADS"] = "2"

from paraview import servermanager, simple  # noqa: E402
from vtkmodules.util import numpy_support  # noqa: E402

simple.LoadPlugin(args.plugin, ns=globals())
hashes = {}


def sha(data):
    return hashlib.sha256(data).hexdigest()


def set_property(proxy, name, value):
    """Sets a property that exists; returns whether it did."""
    try:
        proxy.GetProperty(name)
    except Exception:
        return False
    if proxy.GetProperty(name) is None:
        return False
    setattr(proxy, name, value)
    return True


def array_hash(array):
    """The hash of one VTK array: its type, shape and values (strings joined by NUL)."""
    head = f"{array.GetClassName()} {array.GetNumberOfTuples()} {array.GetNumberOfComponents()}\n"
    if array.IsA("vtkDataArray"):
        values = numpy_support.vtk_to_numpy(array)
        return sha(head.encode() + np.ascontiguousarray(values).tobytes())
    if array.IsA("vtkStringArray"):
        values = [array.GetValue(i) for i in range(array.GetNumberOfValues())]
        return sha(head.encode() + "\0".join(values).encode("utf-8", "surrogateescape"))
    return sha(head.encode() + b"unhashable " + array.GetClassName().encode())


def record_image(prefix, image, field=True):
    if image is None:
        hashes[f"{prefix}/missing"] = sha(b"")
        return
    geometry = [image.GetDimensions(), image.GetSpacing(), image.GetOrigin()]
    if hasattr(image, "GetDirectionMatrix"):
        m = image.GetDirectionMatrix()
        geometry.append(tuple(m.GetElement(i, j) for i in range(3) for j in range(3)))
    hashes[f"{prefix}/geometry"] = sha(repr(geometry).encode())
    pd = image.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        array = pd.GetAbstractArray(i)
        hashes[f"{prefix}/point/{array.GetName()}"] = array_hash(array)
    scalars = pd.GetScalars()
    hashes[f"{prefix}/point-scalars"] = sha((scalars.GetName() if scalars else "").encode())
    if field:
        fd = image.GetFieldData()
        for i in range(fd.GetNumberOfArrays()):
            array = fd.GetAbstractArray(i)
            hashes[f"{prefix}/field/{array.GetName()}"] = array_hash(array)


def fetch(proxy, port=0):
    proxy.UpdatePipeline()
    return servermanager.Fetch(proxy, idx=port)


def fusion(a, b, array_a, array_b, strategy, reference, collapse):
    """A fresh InformationFusion (no cache carried from another strategy) with every
    property set."""
    # Every map, as before OutputMeasureMaps existed, so that the keys stay comparable.
    f = InformationFusion(InputA=a, InputB=b, OutputMeasureMaps="All")  # noqa: F821
    set_property(f, "ArrayA", array_a)
    set_property(f, "ArrayB", array_b)
    f.Strategy = strategy
    f.Bins = 256
    f.ReferenceModel = reference
    set_property(f, "AutomaticThreshold", 1)
    f.Threshold = 1.0
    for key, value in collapse.items():
        setattr(f, key, value)
    set_property(f, "Foreground", "All")
    set_property(f, "NumberOfThreads", 0)
    return f


NO_COLLAPSE = {"CollapseMinA": 0.0, "CollapseMaxA": 0.0, "CollapseMinB": 0.0, "CollapseMaxB": 0.0}
COLLAPSE = {"CollapseMinA": 10.0, "CollapseMaxA": 5.0, "CollapseMinB": 2.0, "CollapseMaxB": 20.0}


def phantom_source(**kw):
    ph = MultimodalHeadPhantom()  # noqa: F821
    props = dict(Dimensions=[128, 128, 96], Spacing=[1.5, 1.5, 1.5], Seed=1, CTNoise=6.0,
                 MRNoise=0.02, PartialVolume=1, NumberOfThreads=0)
    props.update(kw)
    for key, value in props.items():
        set_property(ph, key, value)
    return ph


# (a) The default phantom: A = CT (port 0), B = MR-T1 (port 1).
phantom = phantom_source()
hashes["phantom/properties"] = sha(repr([(p, str(phantom.GetPropertyValue(p)))
                                         for p in ("Dimensions", "Spacing", "Seed", "CTNoise",
                                                   "MRNoise", "PartialVolume")]).encode())
record_image("phantom/port0", fetch(phantom, 0))
record_image("phantom/port1", fetch(phantom, 1))
for strategy in STRATEGIES:
    for collapse_name, collapse in (("", NO_COLLAPSE), ("collapse/", COLLAPSE)):
        if collapse_name and not strategy.startswith("NM"):
            continue  # the collapse changes only the normalized strategies' decision
        f = fusion(simple.OutputPort(phantom, 0), simple.OutputPort(phantom, 1), "CT", "MR_T1",
                   strategy, "A", collapse)
        record_image(f"phantom/{collapse_name}{strategy}", fetch(f))
        simple.Delete(f)
    print(f"phantom {strategy} done", file=sys.stderr)

# (b) The stroke pair: A = T1, B = FLAIR (B resampled onto A's grid if they differ).
t1 = simple.OpenDataFile(os.path.join(args.data, "stroke_T1.nii.gz"))
flair = simple.OpenDataFile(os.path.join(args.data, "stroke_FLAIR.nii.gz"))
record_image("stroke/reader/T1", fetch(t1))
record_image("stroke/reader/FLAIR", fetch(flair))
for strategy in STRATEGIES:
    reference = "B" if strategy.endswith("LTT") else "A"
    collapse = COLLAPSE if strategy.startswith("NM") else NO_COLLAPSE
    f = fusion(t1, flair, "stroke_T1", "stroke_FLAIR", strategy, reference, collapse)
    record_image(f"stroke/{strategy}", fetch(f))
    simple.Delete(f)
    print(f"stroke {strategy} done", file=sys.stderr)

# A short, deterministic registration of FLAIR onto T1.
registration = MultimodalRegistration(FixedImage=t1, MovingImage=flair)  # noqa: F821
for key, value in dict(FixedArray="stroke_T1", MovingArray="stroke_FLAIR", TransformType="Rigid",
                       Initialization="Moments", Levels=2, Iterations=20, MetricBins=50,
                       SamplingPercentage=5.0, SamplingStrategy="Random", RandomSeed=121212,
                       NumberOfThreads=1, Deterministic=1).items():
    try:
        set_property(registration, key, value)
    except Exception as e:  # an enumeration entry renamed: say so in the output
        hashes[f"registration/property-error/{key}"] = sha(str(e).encode())
record_image("registration", fetch(registration))
simple.Delete(registration)
print("registration done", file=sys.stderr)


# The "Fusion Volume" representation (as Testing/Python/test_fusion_volume_representation.py,
# through its helper module).
def render_hashes():
    from vtkmodules.vtkIOImage import vtkPNGReader

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Testing", "Python"))
    import infofusion_fusion_volume as fusion_volume

    size = [360, 360]
    ph = phantom_source(Dimensions=[96, 96, 72], Spacing=[2.0, 2.0, 2.0])
    f = fusion(simple.OutputPort(ph, 0), simple.OutputPort(ph, 1), "CT", "MR_T1", "MILTT", "A",
               NO_COLLAPSE)
    f.UpdatePipeline()
    view = fusion_volume.black_view(simple, size)
    rep = fusion_volume.show_fusion_volume(simple, f, view)
    _, _, lut_b, opacity_b = fusion_volume.phantom_transfer_functions(simple)
    rep.LookupTableB = lut_b
    rep.ScalarOpacityFunctionB = opacity_b
    rep.FusionNumberOfThreads = 0  # INFOFUSION_NUM_THREADS decides
    rep.FusionColorMode = "Transfer Functions"
    fusion_volume.aim(simple, view)
    fusion_volume.crop_top_half(rep, f.GetDataInformation().GetBounds())

    folder = tempfile.mkdtemp(prefix="infofusion-hashes-")

    def shot(name):
        reader = vtkPNGReader()
        reader.SetFileName(fusion_volume.screenshot(simple, view, folder, name, size))
        reader.Update()
        pixels = numpy_support.vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())
        return sha(np.ascontiguousarray(pixels).tobytes())

    for threads in (1, 2):
        os.environ["INFOFUSION_NUM_THREADS"] = str(threads)
        for mode in ("Transfer Functions", "Red-Green", "Grey"):
            rep.FusionColorMode = mode
            hashes[f"render/phantom-{mode.replace(' ', '')}/threads{threads}"] = shot(f"{mode}-{threads}")
        rep.FusionColorMode = "Transfer Functions"
        rep.UseCropping = 0
        hashes[f"render/phantom-uncropped/threads{threads}"] = shot(f"uncropped-{threads}")
        rep.UseCropping = 1
    os.environ["INFOFUSION_NUM_THREADS"] = "2"
    simple.Delete(rep)
    simple.Delete(view)
    simple.Delete(f)


if not args.skip_render:
    render_hashes()
    print("render done", file=sys.stderr)

lines = [f"{key} {value}" for key, value in sorted(hashes.items())]
text = "\n".join(lines) + "\n"
sys.stdout.write(text)
if args.output:
    with open(args.output, "w") as out:
        out.write(text)
print(f"{len(lines)} keys", file=sys.stderr)

"""Sub-extent requests on the pipeline's sources (issue 6): the phantom, the reader and the
registration each make exactly the extent asked of them (an UPDATE_EXTENT on
released output data, a piece of n, vtkAlgorithm::UpdateExtent on a fresh filter, a downstream
ExtractSubset), and every voxel of it equals, bit for bit, the same
voxel of the whole-extent output. The field data stays the same."""
import os

import numpy as np

from infofusion_extents import (compare_to_crop, piece_extent, point_arrays, request, same_bits,
                                test_extents)
from infofusion_testing import Checker, MessageCapture, load_plugin, parse_args


def extra(parser):
    parser.add_argument("--dicom", default="", help="folder WriteDicomSeriesFixture wrote")


args = parse_args(extra)
simple = load_plugin(args, globals())
from vtkmodules.vtkCommonDataModel import vtkImageData  # noqa: E402
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline  # noqa: E402

check = Checker()
rng = np.random.default_rng(20260613)


def whole_of(alg, port):
    alg.UpdateInformation()
    whole = list(alg.GetOutputInformation(port).Get(
        vtkStreamingDemandDrivenPipeline.WHOLE_EXTENT()))
    image = vtkImageData()
    image.DeepCopy(request(alg, port, whole))
    return whole, image


def field_arrays(image):
    fd = image.GetFieldData()
    out = {}
    for i in range(fd.GetNumberOfArrays()):
        array = fd.GetAbstractArray(i)
        out[array.GetName()] = [array.GetVariantValue(j).ToString()
                                for j in range(array.GetNumberOfValues())]
    return out


def check_source(label, alg, port=0, extents=None, pieces=(2, 3, 5), geometry=True):
    """Whole output, then every extent of `extents` on `port`, then (port 0) every piece
    of each count in `pieces`."""
    whole, image = whole_of(alg, port)
    whole_arrays = point_arrays(image)
    whole_fields = field_arrays(image)
    check.check(image.GetNumberOfPoints() > 0, f"{label}: whole output is not empty")
    extents = extents if extents is not None else test_extents(whole, rng, 12)
    with MessageCapture() as messages:
        for extent in extents:
            got = request(alg, port, extent)
            compare_to_crop(check, f"{label} extent {extent}", got, whole_arrays, whole, extent)
            if geometry:
                check.check(np.allclose(got.GetSpacing(), image.GetSpacing(), rtol=0, atol=0)
                            and list(got.GetOrigin()) == list(image.GetOrigin())
                            and [got.GetDirectionMatrix().GetElement(r, c) for r in range(3) for c in range(3)]
                            == [image.GetDirectionMatrix().GetElement(r, c) for r in range(3) for c in range(3)],
                            f"{label} extent {extent}: spacing, origin and direction kept")
            check.check(field_arrays(got) == whole_fields,
                        f"{label} extent {extent}: field data {field_arrays(got)} != {whole_fields}")
        if port == 0:
            for n in pieces:
                covered = np.zeros([whole[5] - whole[4] + 1, whole[3] - whole[2] + 1,
                                    whole[1] - whole[0] + 1], dtype=bool)
                for piece in range(n):
                    got = request(alg, 0, whole, piece, n)
                    expected = piece_extent(piece, n, whole)
                    compare_to_crop(check, f"{label} piece {piece} of {n}", got, whole_arrays, whole,
                                    expected)
                    e = expected
                    if e[1] >= e[0] and e[3] >= e[2] and e[5] >= e[4]:
                        covered[e[4]:e[5] + 1, e[2]:e[3] + 1, e[0]:e[1] + 1] = True
                check.check(covered.all(), f"{label}: the {n} pieces cover the whole extent")
    # pvpython sends print() through vtkOutputWindow too: show what was captured.
    print(messages.output)
    check.check("ERROR" not in messages.output,
                f"{label}: no error while making sub-extents")
    # The whole extent again, after all that: still the same.
    if port == 0:
        again = point_arrays(request(alg, 0, whole))
        check.check(all(same_bits(again[k], whole_arrays[k]) for k in whole_arrays),
                    f"{label}: the whole extent after sub-extents is unchanged")
    return whole, whole_arrays


# --- the phantom -------------------------------------------------------------------------
phantom = MultimodalHeadPhantom(Dimensions=[37, 29, 23], PartialVolume=1)  # noqa: F821
ph = phantom.GetClientSideObject()
check_source("phantom CT port", ph, 0)
check_source("phantom MR port", ph, 1, extents=test_extents([0, 36, 0, 28, 0, 22], rng, 6))

# The phantom's sub-extent equals the same voxels of a separately made whole phantom of
# another thread count (each voxel is a function of its index and the seed only).
phantom1 = MultimodalHeadPhantom(Dimensions=[37, 29, 23], NumberOfThreads=1)  # noqa: F821
one = phantom1.GetClientSideObject()
_, whole1 = whole_of(one, 0)
compare_to_crop(check, "phantom vs one-thread phantom", request(ph, 0, [5, 30, 3, 20, 7, 15]),
                point_arrays(whole1), [0, 36, 0, 28, 0, 22], [5, 30, 3, 20, 7, 15])

# More pieces than the extent can be cut into: some pieces are empty, none errors.
tiny = MultimodalHeadPhantom(Dimensions=[3, 3, 3])  # noqa: F821
t = tiny.GetClientSideObject()
_, tiny_whole = whole_of(t, 0)
tiny_arrays = point_arrays(tiny_whole)
empties = 0
with MessageCapture() as messages:
    for piece in range(16):
        request(t, 0, [0, 2, 0, 2, 0, 2], piece, 16)
        expected = piece_extent(piece, 16, [0, 2, 0, 2, 0, 2])
        empty = expected[1] < expected[0] or expected[3] < expected[2] or expected[5] < expected[4]
        empties += empty
        compare_to_crop(check, f"3x3x3 phantom piece {piece} of 16", t.GetOutputDataObject(0),
                        tiny_arrays, [0, 2, 0, 2, 0, 2], expected)
    # An explicitly empty request.
    check.check(request(t, 0, [0, -1, 0, -1, 0, -1]).GetNumberOfPoints() == 0, "empty UpdateExtent: no voxels")
check.check(empties > 0, f"16 pieces of 3x3x3 include empty ones ({empties})")
print(messages.output)
check.check("ERROR" not in messages.output, "empty pieces give no error")

# A downstream ExtractSubset asks only its VOI of a fresh phantom (the ParaView route).
fresh_phantom = MultimodalHeadPhantom(Dimensions=[37, 29, 23])  # noqa: F821
voi = simple.ExtractSubset(Input=simple.OutputPort(fresh_phantom, 1), VOI=[4, 20, 0, 28, 10, 12])
voi.UpdatePipeline()
requested = fresh_phantom.GetClientSideObject().GetOutputDataObject(1)
check.check(list(requested.GetExtent()) == [4, 20, 0, 28, 10, 12],
            f"ExtractSubset made the phantom produce only its VOI: {requested.GetExtent()}")

# --- the reader --------------------------------------------------------------------------
def check_reader(label, path, count=10):
    reader = simple.OpenDataFile(path)  # noqa: F821
    if reader is None:
        check.check(False, f"{label}: OpenDataFile({path}) gave no reader")
        return
    alg = reader.GetClientSideObject()
    alg.UpdateInformation()
    whole, _ = whole_of(alg, 0)
    check_source(label, alg, 0, extents=test_extents(whole, rng, count))
    simple.Delete(reader)


# The rest reads the real volumes.
if not check.has_data(args, "the reader, MetaImage and registration sub-extents",
                      "stroke_T1.nii.gz", "stroke_T2.nii.gz", "spm_SPECT.nii.gz",
                      "invesalius_cranium_CT.nii.gz", "spm_avg152T1.nii.gz", "spm_PET.nii.gz"):
    check.close()
check_reader("reader stroke_T1 (NIfTI gz, uint8)", os.path.join(args.data, "stroke_T1.nii.gz"))
check_reader("reader stroke_T2 (NIfTI gz, scl_slope: float)", os.path.join(args.data, "stroke_T2.nii.gz"), 6)
check_reader("reader spm_SPECT (int16, mirrored)", os.path.join(args.data, "spm_SPECT.nii.gz"), 6)

# MetaImage: uncompressed (ITK streams the slab) and compressed (read whole, cut).
from vtkmodules.vtkIOImage import vtkMetaImageWriter  # noqa: E402

source = simple.OpenDataFile(os.path.join(args.data, "invesalius_cranium_CT.nii.gz"))  # noqa: F821
source.UpdatePipeline()
ct = vtkImageData()
ct.DeepCopy(source.GetClientSideObject().GetOutputDataObject(0))
simple.Delete(source)
for compressed in (False, True):
    name = os.path.join(args.output, f"cranium_{'z' if compressed else 'raw'}.mha")
    writer = vtkMetaImageWriter()
    writer.SetInputData(ct)
    writer.SetFileName(name)
    writer.SetCompression(compressed)
    writer.Write()
    check_reader(f"reader MetaImage {'compressed' if compressed else 'raw (streamed)'}", name, 8)

if args.dicom:
    check_reader("reader DICOM series (slices streamed)", os.path.join(args.dicom, "series"), 8)

# --- the registration --------------------------------------------------------------------
t1 = simple.OpenDataFile(os.path.join(args.data, "spm_avg152T1.nii.gz"))  # noqa: F821
pet = simple.OpenDataFile(os.path.join(args.data, "spm_PET.nii.gz"))  # noqa: F821
registration = MultimodalRegistration(FixedImage=t1, MovingImage=pet,  # noqa: F821
                                      Levels=2, Iterations=30)
reg = registration.GetClientSideObject()
whole_reg, reg_arrays = check_source("registration", reg, 0,
                                     extents=test_extents([0, 90, 0, 108, 0, 90], rng, 8),
                                     pieces=(2, 3))
check.check(list(reg.GetOutputDataObject(0).GetFieldData().GetArray("Transform").GetTuple(0))
            != [1.0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "registration moved the PET")

# A registration not reused across extents gives the same crop: a fresh filter asked
# only a sub-extent first.
fresh = MultimodalRegistration(FixedImage=t1, MovingImage=pet, Levels=2, Iterations=30)  # noqa: F821
f = fresh.GetClientSideObject()
f.UpdateExtent([10, 70, 5, 100, 40, 60])  # a fresh filter: plain UpdateExtent
compare_to_crop(check, "fresh registration, sub-extent first", f.GetOutputDataObject(0),
                reg_arrays, whole_reg, [10, 70, 5, 100, 40, 60])

# An empty extent of the registration: no voxels, no error, the transform still there.
with MessageCapture() as messages:
    empty = request(reg, 0, [0, -1, 0, -1, 0, -1])
print(messages.output)
check.check(empty.GetNumberOfPoints() == 0 and empty.GetFieldData().GetArray("Transform") is not None,
            "registration: an empty extent gives no voxels and keeps the transform")
check.check("ERROR" not in messages.output, "registration: no error for an empty extent")

# Extents beyond the whole extent (only reachable with UNRESTRICTED_UPDATE_EXTENT: the
# pipeline refuses them otherwise) are refused with an error, without a crash.
for label, alg, expected in (
        ("phantom", ph, "Requested extent 0 40 0 28 0 22 of port 0 is outside the whole extent 0 36 0 28 0 22."),
        ("registration", reg, "The requested extent 0 95 0 108 0 90 is outside the fixed image's extent 0 90 0 108 0 90."),
):
    ext = [0, 40, 0, 28, 0, 22] if label == "phantom" else [0, 95, 0, 108, 0, 90]
    with MessageCapture() as messages:
        request(alg, 0, ext, unrestricted=True)
    check.check(expected in messages.output, f"{label}: refuses an extent beyond the whole one "
                f"with '{expected}', got:\n{messages.output[:600]}")
reader = simple.OpenDataFile(os.path.join(args.data, "stroke_T1.nii.gz"))
with MessageCapture() as messages:
    request(reader.GetClientSideObject(), 0, [0, 130, 0, 159, 0, 139], unrestricted=True)
expected = ("stroke_T1.nii.gz': the requested extent 0 130 0 159 0 139 is outside the whole extent "
            "0 123 0 159 0 139.")
check.check(expected in messages.output, f"reader: refuses an extent beyond the whole one, got:\n"
            f"{messages.output[:600]}")

check.close()

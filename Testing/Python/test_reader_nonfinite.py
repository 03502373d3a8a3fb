"""NaN and infinite voxels survive the medical image reader in every format (issue 12,
item 5). ITK 5.2 reads NIfTI through niftilib, whose nifti_read_buffer replaces every NaN
and infinite float32/float64 voxel with 0; the reader reads a float NIfTI's voxels itself.

Small volumes holding NaN, +inf, -inf, -0, the float extremes and a denormal are written with
numpy and hand-made headers (infofusion_reader) as .nii, .nii.gz (both byte orders, float32
and float64, with and without scl_slope/scl_inter, 4-D), .nrrd (raw, gzip), .nhdr, .mha
(raw, zlib) and .mhd, read back with OpenDataFile and compared bit for bit; a scaled file is
compared with double(raw) * slope + inter cast to the voxel type, as ITK computes it. A
sub-extent (ExtractSubset) of a .nii.gz keeps them too."""
import gzip
import os

import numpy as np

from infofusion_testing import Checker, MessageCapture, fetch_image, load_plugin, parse_args
from infofusion_reader import (geometry, rotation, voxels, write_metaimage, write_nifti,
                               write_nrrd)

args = parse_args()
simple = load_plugin(args, globals())
check = Checker()
out = args.output

shape = (3, 4, 5)  # z, y, x
spacing, origin, direction = (0.5, 0.75, 2.0), (1.25, -2.5, 3.75), rotation(25.0, -40.0)
rng = np.random.default_rng(12)


def special_volume(dtype):
    info = np.finfo(dtype)
    values = rng.normal(0.0, 100.0, size=shape).astype(dtype)
    flat = values.reshape(-1)
    flat[0] = np.nan
    flat[1] = np.inf
    flat[2] = -np.inf
    flat[7] = np.nan
    flat[11] = -0.0
    flat[13] = info.max
    flat[17] = -info.max
    flat[19] = info.tiny / 4  # a denormal
    flat[23] = np.inf
    flat[-1] = np.nan  # the last voxel of the file
    return values


volume32 = special_volume(np.float32)
volume64 = special_volume(np.float64)


def bits(values):
    values = np.ascontiguousarray(values)
    return values.view(np.uint32 if values.dtype == np.float32 else np.uint64)


def same(got, expected):
    """Bit for bit, except that any NaN matches any NaN (a scaled NaN may change payload)."""
    if got.shape != expected.shape or got.dtype != expected.dtype:
        return False
    nan = np.isnan(expected)
    return bool(np.array_equal(np.isnan(got), nan) and
                np.array_equal(bits(got)[~nan], bits(expected)[~nan]))


def counts(values):
    return (int(np.isnan(values).sum()), int(np.isposinf(values).sum()),
            int(np.isneginf(values).sum()))


def expect(path, expected, stem):
    name = os.path.basename(path)
    reader = simple.OpenDataFile(path)
    check.check(reader is not None and reader.GetXMLName() == "MedicalImageReader",
                f"{name}: OpenDataFile picks the MedicalImageReader")
    image = fetch_image(reader)
    dims, got_spacing, got_origin, got_direction = geometry(image)
    check.check(dims == expected.shape[::-1], f"{name}: dimensions {dims}")
    check.check(np.allclose(got_spacing, spacing, atol=1e-6), f"{name}: spacing {got_spacing}")
    check.check(np.allclose(got_origin, origin, atol=1e-5), f"{name}: origin {got_origin}")
    check.check(np.allclose(got_direction, direction, atol=1e-6), f"{name}: direction")
    try:
        got = voxels(image, stem)
    except KeyError as error:
        check.check(False, f"{name}: {error}")
        return None
    ok = same(got, expected)
    print(f"{name:28s} {str(got.dtype):8s} NaN/+inf/-inf read {counts(got)}, "
          f"written {counts(expected)}: {'kept' if ok else 'CHANGED'}")
    check.check(ok, f"{name}: the voxels differ from those written (NaN/+inf/-inf read "
                    f"{counts(got)}, written {counts(expected)}; first values "
                    f"{got.reshape(-1)[:4].tolist()})")
    simple.Delete(reader)
    return got


cases = []
for dtype, volume in ((np.float32, volume32), (np.float64, volume64)):
    tag = np.dtype(dtype).name
    cases += [
        (f"{tag}.nii", lambda p, v=volume: write_nifti(p, v, spacing, origin, direction), volume),
        (f"{tag}.nii.gz", lambda p, v=volume: write_nifti(p, v, spacing, origin, direction), volume),
        (f"{tag}_big.nii", lambda p, v=volume: write_nifti(p, v, spacing, origin, direction,
                                                          big_endian=True), volume),
        (f"{tag}_big.nii.gz", lambda p, v=volume: write_nifti(p, v, spacing, origin, direction,
                                                             big_endian=True), volume),
        (f"{tag}.nrrd", lambda p, v=volume: write_nrrd(p, v, spacing, origin, direction), volume),
        (f"{tag}_gzip.nrrd", lambda p, v=volume: write_nrrd(p, v, spacing, origin, direction,
                                                           "gzip"), volume),
        (f"{tag}.nhdr", lambda p, v=volume: write_nrrd(p, v, spacing, origin, direction), volume),
        (f"{tag}.mha", lambda p, v=volume: write_metaimage(p, v, spacing, origin, direction),
         volume),
        (f"{tag}_zlib.mha", lambda p, v=volume: write_metaimage(p, v, spacing, origin, direction,
                                                               compress=True), volume),
        (f"{tag}.mhd", lambda p, v=volume: write_metaimage(p, v, spacing, origin, direction),
         volume),
    ]


def stem_of(file_name):
    for extension in (".nii.gz", ".nii", ".mha", ".mhd", ".nrrd", ".nhdr"):
        if file_name.endswith(extension):
            return file_name[: -len(extension)]
    return file_name


for file_name, write, expected in cases:
    path = os.path.join(out, file_name)
    write(path)
    expect(path, expected, stem_of(file_name))


def itk_scaled(raw, slope, inter):
    """ITK 5.2's RescaleFunction: T(double(raw) * slope + inter), slope/inter as float."""
    scaled = raw.astype(np.float64) * float(np.float32(slope)) + float(np.float32(inter))
    return scaled.astype(raw.dtype)


# scl_slope/scl_inter on float data: NaN stays NaN; a negative slope swaps the infinities.
with np.errstate(invalid="ignore", over="ignore"):
    for dtype, volume in ((np.float32, volume32), (np.float64, volume64)):
        tag = np.dtype(dtype).name
        for label, slope, inter in (("scaled", 2.5, -1.25), ("negated", -0.5, 3.0),
                                    ("shifted", 1.0, 7.0)):
            for extension in (".nii", ".nii.gz"):
                file_name = f"{tag}_{label}{extension}"
                path = os.path.join(out, file_name)
                write_nifti(path, volume, spacing, origin, direction, slope=slope, inter=inter)
                expect(path, itk_scaled(volume, slope, inter), stem_of(file_name))
        # A NaN slope is niftilib's 0, which ITK reads as 1: no scaling at all.
        file_name = f"{tag}_nanslope.nii"
        path = os.path.join(out, file_name)
        write_nifti(path, volume, spacing, origin, direction, slope=float("nan"), inter=0.0)
        expect(path, volume, stem_of(file_name))

# A 4-D float NIfTI gives its first volume, non-finite values kept.
series = np.stack([volume32, np.zeros_like(volume32), -volume32])
for extension in (".nii", ".nii.gz"):
    path = os.path.join(out, "series" + extension)
    write_nifti(path, series, spacing, origin, direction)
    expect(path, volume32, "series")

# A sub-extent of a float .nii.gz (the reader makes the UPDATE_EXTENT asked).
path = os.path.join(out, "float32.nii.gz")
reader = simple.OpenDataFile(path)
subset = simple.ExtractSubset(Input=reader, VOI=[0, 2, 0, 3, 0, 1])
image = fetch_image(subset)
nx, ny, nz = image.GetDimensions()
got = voxels(image, "float32")
expected = volume32[0:2, 0:4, 0:3]
check.check(same(got, expected), f"sub-extent 0 2 0 3 0 1 of float32.nii.gz: {counts(got)} vs "
                                 f"{counts(expected)}")

# Integer NIfTI with scaling is unchanged (ITK reads it; no non-finite value can arise).
volume16 = rng.integers(-2000, 3000, size=shape).astype(np.int16)
path = os.path.join(out, "int16_scaled.nii.gz")
write_nifti(path, volume16, spacing, origin, direction, slope=0.25, inter=-3.5)
# ITK casts the raw voxels to float first, then scales in double.
expect(path, itk_scaled(volume16.astype(np.float32), 0.25, -3.5), "int16_scaled")

# A truncated float NIfTI is still refused before any voxel is read (the same checks as
# every other NIfTI: ITK 5.2 alone would read a short file without an error).
whole = open(os.path.join(out, "float32.nii"), "rb").read()
for file_name, payload in (("cut.nii", whole[:-9]), ("cut.nii.gz", gzip.compress(whole[:-9]))):
    path = os.path.join(out, file_name)
    with open(path, "wb") as f:
        f.write(payload)
    with MessageCapture() as capture:
        reader = globals()["MedicalImageReader"](FileName=path)
        image = fetch_image(reader)
    text = capture.output
    check.check(image.GetNumberOfPoints() == 0, f"{file_name}: a truncated file gives no voxels")
    check.check(f"Cannot read '{path}'" in text and "it is truncated" in text,
                f"{file_name}: the error says it is truncated: {text[-300:]}")
    simple.Delete(reader)

check.close()

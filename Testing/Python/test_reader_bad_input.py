"""Bad inputs to the medical image reader, opened in child pvpython runs (this script with
--reader-child): each must leave the child alive (no crash), give an empty output and print
an error that names the file and says what is wrong."""
import gzip
import os
import shutil
import struct
import sys
import zlib
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from infofusion_testing import Checker, parse_args
from infofusion_reader import (add_child_arguments, child_main, metaimage_header,
                               nifti_header_bytes, nrrd_header, rotation, run_children, write_nifti)


def extra(parser):
    add_child_arguments(parser)
    parser.add_argument("--pvpython", default="pvpython", help="pvpython for the child runs")


args = parse_args(extra)
if args.reader_child:
    child_main(args)
    sys.exit(0)

check = Checker()
out = os.path.join(args.output, "inputs")  # this test's own folder, rebuilt on every run
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
rng = np.random.default_rng(7)
volume = rng.integers(-100, 100, size=(2, 3, 4)).astype(np.int16)
spacing, origin, direction = (0.5, 0.75, 2.0), (1.0, 2.0, 3.0), rotation(10.0, 20.0)
stroke = os.path.join(args.data, "stroke_T1.nii.gz")


def path_of(name):
    return os.path.join(out, name)


def write(name, payload):
    with open(path_of(name), "wb") as f:
        f.write(payload)
    return path_of(name)


def nifti(name, **header):
    return write(name, nifti_header_bytes((4, 3, 2), np.int16, spacing, origin, direction,
                                          **header) + volume.tobytes())


def patched_nifti(name, offset, fmt, *values):
    header = bytearray(nifti_header_bytes((4, 3, 2), np.int16, spacing, origin, direction))
    struct.pack_into(fmt, header, offset, *values)
    return write(name, bytes(header) + volume.tobytes())


# (label, path, message fragments expected in the error, kind, via): kind "error" must give
# an empty output, "warning" must read (the 4-D case) and warn; via "open" goes through
# OpenDataFile, "proxy" through MedicalImageReader(FileName=...) (for paths OpenDataFile
# itself refuses or gives to another reader).
cases = []


def case(label, path, *fragments, kind="error", via="open"):
    cases.append((label, path, fragments, kind, via))


case("missing file", path_of("no_such_file.nii.gz"), "the file does not exist", via="proxy")
case("empty file", write("empty.nii.gz", b""), "the file is empty")
case("empty .mha", write("empty.mha", b""), "the file is empty")
garbage = rng.integers(0, 256, size=4096).astype(np.uint8).tobytes()
case("garbage .nii", write("garbage.nii", garbage), "is not a NIfTI-1 file")
case("garbage .nii.gz", write("garbage.nii.gz", garbage), "is not a NIfTI-1 file")
case("corrupt gzip .nii.gz", write("corrupt.nii.gz", b"\x1f\x8b\x08\x00" + garbage),
     "gzip stream")
case("garbage .mha", write("garbage.mha", garbage), "is not a MetaImage header")
case("garbage .nrrd", write("garbage.nrrd", garbage), "is not a NRRD file")
case("text file, unknown extension", write("notes.txt", b"hello\n"),
     "neither NIfTI (.nii, .nii.gz), MetaImage", via="proxy")
if check.has_data(args, "the four files cut from stroke_T1", "stroke_T1.nii.gz"):
    with open(stroke, "rb") as f:
        stroke_bytes = f.read()
    case("truncated .nii.gz (first 5000 bytes)", write("truncated.nii.gz", stroke_bytes[:5000]),
         "its gzip stream ends after", "it is truncated")
    stroke_raw = gzip.decompress(stroke_bytes)
    case("truncated .nii (half)", write("truncated.nii", stroke_raw[: len(stroke_raw) // 2]),
         "bytes of voxel data where the header describes 2777600", "it is truncated")
    case("header-only .nii", write("header_only.nii", stroke_raw[:352]),
         "holds 0 bytes of voxel data", "it is truncated")
    case("short NIfTI header", write("short_header.nii", stroke_raw[:200]),
         "is too short for a NIfTI-1 header (200 bytes")
case("NIfTI-2 header", write("nifti2.nii", struct.pack("<i", 540) + bytes(600)),
     "is a NIfTI-2 file")
case("Analyze-style .nii (no magic)", nifti("nomagic.nii", magic=b"\0\0\0\0"),
     "has no single-file NIfTI-1 magic")
case("NIfTI vector (dim[5] = 3)", nifti("vector.nii", dim5=3),
     "stores 3 values per voxel (dim[5])", "only single-component")
case("NIfTI RGB24", write("rgb.nii", nifti_header_bytes((4, 3, 2), np.uint8, spacing, origin,
                                                       direction, datatype=128) + bytes(72)),
     "stores multi-component voxels (NIfTI datatype 128")
case("NIfTI negative dimension", patched_nifti("negdim.nii", 42, "<h", -5),
     "has an invalid dimension dim[1] = -5")
case("NIfTI dim[0] = 9", patched_nifti("rank9.nii", 40, "<h", 9), "has an invalid dim[0] = 9")
case("NIfTI huge dimensions", patched_nifti("huge.nii", 40, "<5h", 4, 32767, 32767, 32767, 32767),
     "more than the 32 GiB this reader accepts")
case("NIfTI NaN spacing", patched_nifti("nanspacing.nii", 80, "<f", float("nan")),
     "has an invalid voxel spacing pixdim[1] = nan")
case("NIfTI zero spacing", patched_nifti("zerospacing.nii", 84, "<f", 0.0),
     "has an invalid voxel spacing pixdim[2] = 0")
case("NIfTI unknown datatype", patched_nifti("datatype.nii", 70, "<h", 77),
     "has an unsupported NIfTI datatype 77")
case("NIfTI bad vox_offset", patched_nifti("voxoffset.nii", 108, "<f", -10.0),
     "has an invalid vox_offset -10")
case("NIfTI singular sform", patched_nifti("singular.nii", 280, "<12f", *([0.0] * 12)),
     "reading the header failed in ITK", "orthonormal")

# Issue 6's rows: zero dimensions, a header that lies about the file's size, spacing.
case("NIfTI zero dimension", patched_nifti("zerodim.nii", 44, "<h", 0),
     "has an invalid dimension dim[2] = 0")
case("NIfTI dim[0] = 0", patched_nifti("rank0.nii", 40, "<h", 0), "has an invalid dim[0] = 0")
case("NIfTI vox_offset beyond the end of the file",
     patched_nifti("voxoffset_far.nii", 108, "<f", 100000.0),
     "holds 0 bytes of voxel data where the header describes 48", "it is truncated")
case("NIfTI dimensions larger than the file", patched_nifti("bigdims.nii", 42, "<3h", 40, 30, 20),
     "holds 48 bytes of voxel data where the header describes 48000", "it is truncated")
case("NIfTI infinite spacing", patched_nifti("infspacing.nii", 88, "<f", float("inf")),
     "has an invalid voxel spacing pixdim[3] = inf")

write_nifti(path_of("timeseries.nii.gz"), np.stack([volume, volume]), spacing, origin, direction)
case("4-D NIfTI", path_of("timeseries.nii.gz"), "it is 4-D with 2 volumes",
     "only the first volume is read", kind="warning")

# MetaImage.
raw_header = metaimage_header(volume, spacing, origin, direction, "missing.raw")
case("MetaImage with its .raw missing", write("missing_raw.mhd", raw_header),
     "its data file", "missing.raw' does not exist")
write("short.raw", volume.tobytes()[:20])
case("MetaImage with a short .raw", write("short_raw.mhd", metaimage_header(
    volume, spacing, origin, direction, "short.raw")),
    "the data file", "holds 20 bytes of voxel data where the header describes 48",
    "it is truncated")
case("MetaImage LOCAL data cut short", write("short_local.mha", metaimage_header(
    volume, spacing, origin, direction) + volume.tobytes()[:30]),
    "the file holds 30 bytes of voxel data where the header describes 48")
packed = zlib.compress(volume.tobytes())
case("compressed MetaImage cut short", write("short_zipped.mha", metaimage_header(
    volume, spacing, origin, direction, compressed_size=len(packed)) + packed[: len(packed) // 2]),
    "it is truncated")
case("MetaImage with 3 channels", write("channels.mha", metaimage_header(
    volume, spacing, origin, direction, channels=3) + volume.tobytes() * 3),
    "has 3 channels per voxel", "only single-component")
case("MetaImage vector type", write("array.mha", metaimage_header(
    volume, spacing, origin, direction, element_type="MET_SHORT_ARRAY") + volume.tobytes()),
    "is vector-valued")
good_mha = metaimage_header(volume, spacing, origin, direction).decode()
for label, old, new, fragment in [
        ("zero spacing", "ElementSpacing = 0.5", "ElementSpacing = 0", "invalid ElementSpacing"),
        ("infinite spacing", "ElementSpacing = 0.5", "ElementSpacing = inf",
         "invalid ElementSpacing"),
        ("negative size", "DimSize = 4", "DimSize = -4", "invalid DimSize"),
        ("zero size", "DimSize = 4", "DimSize = 0", "invalid DimSize"),
        ("too few sizes", "DimSize = 4 3 2", "DimSize = 4 3", "values in DimSize"),
        ("NDims 99", "NDims = 3", "NDims = 99", "has NDims = 99"),
        ("huge sizes", "DimSize = 4 3 2", "DimSize = 2000000000 2000000000 2000000000",
         "more than the 32 GiB"),
        ("unknown type", "ElementType = MET_SHORT", "ElementType = MET_QUATERNION",
         "unsupported ElementType"),
        ("no ElementDataFile", "ElementDataFile = LOCAL", "", "no ElementDataFile field"),
        ("NaN spacing", "ElementSpacing = 0.5", "ElementSpacing = nan", "invalid ElementSpacing"),
        ("negative spacing", "ElementSpacing = 0.5", "ElementSpacing = -0.5",
         "invalid ElementSpacing"),
        ("zero NDims", "NDims = 3", "NDims = 0", "has NDims = 0")]:
    name = "mha_" + label.replace(" ", "_") + ".mha"
    voxels = volume.tobytes() if "ElementDataFile" in new else b""
    case(f"MetaImage {label}", write(name, good_mha.replace(old, new).encode() + voxels),
         fragment)

# 4 x (2^31-1) voxels of 2 bytes is 2^125 bytes: the product overflows 64 bits, which the
# division-based check catches before multiplying.
huge4d = (good_mha.replace("NDims = 3", "NDims = 4")
          .replace("DimSize = 4 3 2", "DimSize = 2147483647 2147483647 2147483647 2147483647")
          .replace("ElementSpacing = 0.5 0.75 2.0", "ElementSpacing = 0.5 0.75 2.0 1.0"))
huge4d = "\n".join(line for line in huge4d.split("\n")
                    if not line.startswith(("TransformMatrix", "Offset")))
case("MetaImage dimensions x type size overflowing 64 bits",
     write("mha_overflow.mha", huge4d.encode() + volume.tobytes()),
     "describes 2147483647 x 2147483647 x 2147483647 x 2147483647 voxels of 2 bytes, "
     "more than the 32 GiB this reader accepts")
# A direction matrix that is not orthonormal (a shear) and a singular one.
sheared = np.array([[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
case("MetaImage sheared TransformMatrix (not orthonormal)", write("mha_sheared.mha",
     metaimage_header(volume, spacing, origin, sheared) + volume.tobytes()),
     "has a direction matrix that is not orthonormal")
singular = np.array([[1.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
case("MetaImage singular TransformMatrix", write("mha_singular.mha",
     metaimage_header(volume, spacing, origin, singular) + volume.tobytes()),
     "has a degenerate orientation (its direction matrix is singular)")

# NRRD.
case("NRRD raw cut short", write("short.nrrd", nrrd_header(volume, spacing, origin, direction)
                                 + b"\n" + volume.tobytes()[:20]),
     "the file holds 20 bytes of voxel data where the header describes 48")
gz = gzip.compress(volume.tobytes())
case("NRRD gzip cut short", write("short_gzip.nrrd", nrrd_header(
    volume, spacing, origin, direction, "gzip") + b"\n" + gz[: len(gz) // 2]),
    "reading the voxels failed in ITK", "expected 48 bytes but received")
case("NRRD detached, data missing", write("missing.nhdr", nrrd_header(
    volume, spacing, origin, direction, data_file="absent.raw")),
    "absent.raw' does not exist")
case("NRRD vector axis", write("vector.nrrd", nrrd_header(
    volume, spacing, origin, direction, kinds="vector domain domain domain",
    sizes="3 4 3 2").replace(b"dimension: 3", b"dimension: 4").replace(
    b"space directions: ", b"space directions: none ") + b"\n" + volume.tobytes() * 3),
    "has 3 components per voxel", "only single-component")
good_nrrd = nrrd_header(volume, spacing, origin, direction).decode()
for label, old, new, fragment in [
        ("zero size", "sizes: 4", "sizes: 0", "invalid 'sizes' field"),
        ("unknown type", "type: short", "type: quaternion", "unsupported NRRD type"),
        ("unknown encoding", "encoding: raw", "encoding: lz4", "unsupported NRRD encoding"),
        ("infinite direction", "space directions: (", "space directions: (inf,",
         "invalid space direction"),
        ("dimension 7", "dimension: 3", "dimension: 7", "has dimension 7"),
        ("huge sizes", "sizes: 4 3 2", "sizes: 2000000000 2000000000 2000000000",
         "more than the 32 GiB"),
        ("negative size", "sizes: 4", "sizes: -4", "invalid 'sizes' field")]:
    name = "nrrd_" + label.replace(" ", "_") + ".nrrd"
    case(f"NRRD {label}", write(name, good_nrrd.replace(old, new, 1).encode() + b"\n" +
                                volume.tobytes()), fragment)

nrrd4d = (good_nrrd.replace("dimension: 3", "dimension: 4")
          .replace("sizes: 4 3 2", "sizes: 2147483647 2147483647 2147483647 2147483647"))
case("NRRD dimensions x type size overflowing 64 bits",
     write("nrrd_overflow.nrrd", nrrd4d.encode() + b"\n" + volume.tobytes()),
     "describes 2147483647 x 2147483647 x 2147483647 x 2147483647 voxels of 2 bytes, "
     "more than the 32 GiB this reader accepts")
# Space directions that are not orthogonal: ITK takes their norms as the spacing and the
# unit vectors as the direction, which is then not orthonormal.
case("NRRD non-orthogonal space directions", write("sheared.nrrd", nrrd_header(
    volume, spacing, origin, sheared) + b"\n" + volume.tobytes()),
    "has a direction matrix that is not orthonormal")

# A folder without DICOM (opened through the proxy: OpenDataFile finds no reader for it).
os.makedirs(path_of("not_dicom"), exist_ok=True)
write(os.path.join("not_dicom", "readme.txt"), b"not a DICOM file\n")
case("folder without DICOM", path_of("not_dicom"), "GDCM found no DICOM series", via="proxy")
# A file with the DICOM preamble but nothing valid after it.
os.makedirs(path_of("broken_dicom"), exist_ok=True)
case("broken DICOM file", write(os.path.join("broken_dicom", "IM0001"),
                                bytes(128) + b"DICM" + garbage[:64]),
     "GDCM found no DICOM series")

# Two children side by side (two cores), each taking every other case.
script = os.path.abspath(__file__)
halves = [cases[0::2], cases[1::2]]
with ThreadPoolExecutor(max_workers=2) as pool:
    runs = list(pool.map(lambda half: run_children(script, args, [(c[4], c[1]) for c in half]),
                         halves))
results = [None] * len(cases)
results[0::2], results[1::2] = runs

for (label, path, fragments, kind, via), (crashed, stdout, stderr) in zip(cases, results):
    print(f"--- {label}")
    errors = [line for line in stderr.splitlines() if "Cannot read" in line or "WARN" in line]
    for line in errors[:2]:
        print("   ", line.strip()[-200:])
    check.check(not crashed, f"{label}: the child survives it; its output ends with: "
                             f"{stdout[-300:]} {stderr[-900:]}")
    points = [line for line in stdout.splitlines() if line.startswith("POINTS")]
    check.check("READER MedicalImageReader" in stdout,
                f"{label}: the MedicalImageReader handled it ({stdout.strip()[:200]})")
    if kind == "error":
        check.check(points == ["POINTS 0"], f"{label}: the output is empty ({points})")
        check.check(f"Cannot read '{path}'" in stderr, f"{label}: the error names the file")
    else:
        check.check(points == [f"POINTS {volume.size}"], f"{label}: one volume comes out")
        check.check("WARN" in stderr and "Cannot read" not in stderr,
                    f"{label}: a warning and no error")
    for fragment in fragments:
        check.check(fragment in stderr, f"{label}: the message says {fragment!r}; stderr: "
                                        f"{stderr[-400:]}")

check.close()

"""The medical image writer (vtkMedicalImageWriter, xml/MedicalImageWriter.xml), issue 12
item 4: read -> InformationFusion (default strategy) -> SaveData(..., ArrayName=...) -> read,
for every extension (.nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd; NRRD and MetaImage also
uncompressed), on the oblique stroke_T1 (B = stroke_T2) and on spm_SPECT, whose x axis is
mirrored (B = spm_avg152T1, resampled onto it). Written: Fused, a raw and a normalized measure
map (NaN in the background), Source (uint8) and A's own array.

Checked: the same voxels, bit for bit and in the same type; the same geometry (the reader's
spacing, origin and direction matrix) and the same physical point for every voxel index
(corners and a random sample, index -> physical through each image's own matrix), within
1e-4 mm. Also: NaN and +-inf through the writer, every VTK scalar type ITK stores, a crop
(an extent not starting at 0), a negative spacing, upper-case extensions, the writer in
ParaView's factory (File > Save Data). Prints the figures per format and the time to write
the thesis-size (512 x 512 x 29) fused phantom as .nii.gz (a figure, not an assertion).
Without ../shared/data the real pairs are skipped (exit 77 once the rest passed)."""
import os
import shutil
import time

import numpy as np

from infofusion_testing import (Checker, MessageCapture, fetch_image, image_source, load_plugin,
                                parse_args, point_array)
from infofusion_reader import geometry

args = parse_args()
simple = load_plugin(args, globals())
check = Checker()
out = os.path.join(args.output, "files")
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)

EXTENSIONS = [(".nii", {}), (".nii.gz", {}), (".nrrd", {}), (".nrrd", {"UseCompression": 0}),
              (".nhdr", {}), (".nhdr", {"UseCompression": 0}), (".mha", {}),
              (".mha", {"UseCompression": 0}), (".mhd", {}), (".mhd", {"UseCompression": 0})]
TOLERANCE_MM = 1e-4
rng = np.random.default_rng(2026)
figures = {}  # (group, format) -> [max voxel difference, max position difference]


def bits(values):
    values = np.ascontiguousarray(values)
    if values.dtype.kind != "f":
        return values
    return values.view(np.uint32 if values.dtype.itemsize == 4 else np.uint64)


def voxel_difference(got, expected):
    """(identical, largest |difference| over voxels finite in both, NaN/inf pattern same)."""
    if got.shape != expected.shape or got.dtype != expected.dtype:
        return False, float("inf"), False
    if expected.dtype.kind == "f":
        nan = np.isnan(expected)
        pattern = bool(np.array_equal(np.isnan(got), nan) and
                       np.array_equal(np.isposinf(got), np.isposinf(expected)) and
                       np.array_equal(np.isneginf(got), np.isneginf(expected)))
        finite = np.isfinite(expected) & np.isfinite(got)
        largest = float(np.max(np.abs(got[finite].astype(np.float64) -
                                      expected[finite].astype(np.float64)), initial=0.0))
        identical = pattern and bool(np.array_equal(bits(got)[~nan], bits(expected)[~nan]))
        return identical, largest, pattern
    largest = float(np.max(np.abs(got.astype(np.float64) - expected.astype(np.float64)),
                           initial=0.0))
    return bool(np.array_equal(got, expected)), largest, True


def index_to_physical(image):
    """(4x4 matrix) physical = D diag(s) ijk + origin, for the image's own extent indices."""
    m = image.GetDirectionMatrix()
    d = np.array([[m.GetElement(r, c) for c in range(3)] for r in range(3)])
    matrix = np.eye(4)
    matrix[:3, :3] = d @ np.diag(image.GetSpacing())
    matrix[:3, 3] = image.GetOrigin()
    return matrix


def sample_indices(dims):
    nx, ny, nz = dims
    corners = np.array([[i, j, k] for i in (0, nx - 1) for j in (0, ny - 1) for k in (0, nz - 1)])
    random = np.column_stack([rng.integers(0, n, size=500) for n in dims])
    return np.vstack([corners, random])


def position_difference(original, written, offset=(0, 0, 0)):
    """Largest distance (mm) between the physical point of voxel ijk of `written` (extent from
    0) and of voxel ijk + offset of `original`, over corners and a sample; also checked with
    vtkImageData.TransformIndexToPhysicalPoint at the corners."""
    dims = written.GetDimensions()
    ijk = sample_indices(dims)
    homogeneous = np.column_stack([ijk, np.ones(len(ijk))])
    shifted = np.column_stack([ijk + np.asarray(offset) + np.asarray(original.GetExtent()[0::2]),
                               np.ones(len(ijk))])
    a = (index_to_physical(original) @ shifted.T).T[:, :3]
    b = (index_to_physical(written) @ homogeneous.T).T[:, :3]
    largest = float(np.max(np.linalg.norm(a - b, axis=1)))
    for i, j, k in ijk[:8]:
        p, q = [0.0] * 3, [0.0] * 3
        e = original.GetExtent()
        original.TransformIndexToPhysicalPoint(int(i + offset[0] + e[0]), int(j + offset[1] + e[2]),
                                               int(k + offset[2] + e[4]), p)
        written.TransformIndexToPhysicalPoint(int(i), int(j), int(k), q)
        largest = max(largest, float(np.linalg.norm(np.subtract(p, q))))
    return largest


def stem_of(file_name):
    lower = file_name.lower()
    for extension in (".nii.gz", ".nii", ".mha", ".mhd", ".nrrd", ".nhdr"):
        if lower.endswith(extension):
            return file_name[: -len(extension)]
    return file_name


def read_back(path):
    reader = simple.OpenDataFile(path)
    check.check(reader is not None and reader.GetXMLName() == "MedicalImageReader",
                f"{os.path.basename(path)}: OpenDataFile picks the MedicalImageReader")
    image = fetch_image(reader)
    result = image.NewInstance()
    result.DeepCopy(image)
    simple.Delete(reader)
    return result


def round_trip(label, source, original, array, extension, options, offset=(0, 0, 0),
               record=None):
    """Writes `array` of `source` (whose output is `original`) and compares the file read
    back. Returns (voxel difference, position difference)."""
    tag = "_".join(f"{k}{v}" for k, v in options.items())
    file_name = f"{label}_{array}{'_' + tag if tag else ''}{extension}"
    path = os.path.join(out, file_name)
    with MessageCapture() as capture:
        if extension == extension.lower():
            simple.SaveData(path, proxy=source, ArrayName=array, **options)
        else:  # ParaView's writer factory matches extensions case-sensitively
            writer = simple.servermanager.writers.MedicalImageWriter(
                Input=source, FileName=path, ArrayName=array, **options)
            writer.UpdatePipeline()
            simple.Delete(writer)
    check.check("ERR" not in capture.output and "Cannot write" not in capture.output,
                f"{file_name}: written without an error: {capture.output[-300:]}")
    leftovers = [name for name in os.listdir(out) if ".writing-" in name]
    check.check(not leftovers, f"{file_name}: no temporary folder left: {leftovers}")
    back = read_back(path)
    expected = point_array(original, array)
    try:
        got = point_array(back, stem_of(file_name))
    except KeyError as error:
        check.check(False, f"{file_name}: {error}")
        return float("inf"), float("inf")
    if any(offset) or original.GetDimensions() != back.GetDimensions():
        nx, ny, nz = original.GetDimensions()
        bx, by, bz = back.GetDimensions()
        expected = expected.reshape(nz, ny, nx)[offset[2]:offset[2] + bz, offset[1]:offset[1] + by,
                                                offset[0]:offset[0] + bx].reshape(-1)
    identical, largest, pattern = voxel_difference(got, expected)
    check.check(identical, f"{file_name}: voxels differ (type {got.dtype} vs {expected.dtype}, "
                           f"max |diff| {largest}, NaN/inf pattern kept {pattern})")
    position = position_difference(original, back, offset)
    check.check(position <= TOLERANCE_MM, f"{file_name}: physical positions differ by "
                                          f"{position:.3g} mm")
    if not any(offset):
        _, spacing, origin_, direction = geometry(back)
        _, spacing0, origin0, direction0 = geometry(original)
        # A negative spacing is written as a positive one with its direction column flipped.
        direction0 = direction0 * np.sign(spacing0)
        spacing0 = np.abs(spacing0)
        e = original.GetExtent()
        first = [0.0] * 3
        original.TransformIndexToPhysicalPoint(e[0], e[2], e[4], first)
        check.check(np.allclose(spacing, spacing0, atol=1e-5, rtol=0),
                    f"{file_name}: spacing {spacing} vs {spacing0}")
        check.check(np.allclose(origin_, first, atol=TOLERANCE_MM, rtol=0),
                    f"{file_name}: origin {origin_} vs {first}")
        check.check(np.allclose(direction, direction0, atol=1e-6, rtol=0),
                    f"{file_name}: direction {direction.tolist()} vs {direction0.tolist()}")
    if record:
        key = extension + (" (raw)" if options.get("UseCompression") == 0 else "")
        entry = figures.setdefault((record, key), [0.0, 0.0])
        entry[0] = max(entry[0], largest if identical else float("inf"))
        entry[1] = max(entry[1], position)
    return largest, position


# --- The writer is in ParaView's writer factory for every extension (File > Save Data).
a = image_source(np.arange(60, dtype=np.float32), (5, 4, 3), name="probe")
fetch_image(a)  # the GUI offers writers for an updated source (its arrays decide)
factory = simple.servermanager.vtkSMProxyManager.GetProxyManager().GetWriterFactory()
types = factory.GetSupportedFileTypes(a.SMProxy, 0)
check.check("Medical image, ITK" in types and "*.nii.gz" in types and "*.nhdr" in types,
            f"File > Save Data offers the medical image writer: {types[:300]}")
for extension in ("nii", "nii.gz", "nrrd", "nhdr", "mha", "mhd"):
    writer = simple.CreateWriter(os.path.join(out, "probe." + extension), a)
    check.check(writer is not None and writer.GetXMLName() == "MedicalImageWriter",
                f".{extension}: the writer factory picks MedicalImageWriter, not "
                f"{writer.GetXMLName() if writer else None}")
    if writer is not None:
        check.check(writer.ArrayName == "probe", f".{extension}: ArrayName defaults to the "
                                                 f"active scalars ({writer.ArrayName!r})")
        simple.Delete(writer)

# --- The three real pairs through the default fusion.
# spm_SPECT's x axis runs against spm_avg152T1's: SPECT's grid is a rotation (det +1), the
# template's a reflection (det -1, NIfTI's qfac -1), so both kinds of grid are written.
pairs = [("stroke", "stroke_T1.nii.gz", "stroke_T2.nii.gz"),
         ("spect", "spm_SPECT.nii.gz", "spm_avg152T1.nii.gz"),
         ("template", "spm_avg152T1.nii.gz", "spm_SPECT.nii.gz")]
directions = {}
for label, file_a, file_b in pairs:
    if not check.has_data(args, f"the {label} pair", file_a, file_b):
        continue
    reader_a = simple.OpenDataFile(os.path.join(args.data, file_a))
    reader_b = simple.OpenDataFile(os.path.join(args.data, file_b))
    fusion = InformationFusion(InputA=reader_a, InputB=reader_b, OutputMeasureMaps="All")
    fused = fetch_image(fusion)
    names = [fused.GetPointData().GetArrayName(i)
             for i in range(fused.GetPointData().GetNumberOfArrays())]
    normalized = next(n for n in names if n.endswith("_A_Normalized"))
    raw = normalized[: -len("_Normalized")]
    arrays = ["Fused", raw, normalized, "Source", stem_of(file_a)]
    directions[label] = geometry(fused)[3]
    det = np.linalg.det(directions[label])
    print(f"{label}: {fused.GetDimensions()} voxels, direction det {det:+.0f}, arrays {arrays}; "
          f"NaN in {normalized}: {int(np.isnan(point_array(fused, normalized)).sum())}")
    for extension, options in EXTENSIONS:
        for array in arrays:
            round_trip(label, fusion, fused, array, extension, options, record=label)
    # A crop: the extent starts at 10 20 5, so the file's origin is that voxel's position.
    crop = simple.ExtractSubset(Input=fusion, VOI=[10, 60, 20, 70, 5, 40])
    cropped = fetch_image(crop)
    check.check(cropped.GetExtent()[0::2] == (10, 20, 5), f"crop extent {cropped.GetExtent()}")
    for extension in (".nii.gz", ".nrrd", ".mha"):
        round_trip(label + "_crop", crop, cropped, "Fused", extension, {}, record="crops")
    for proxy in (crop, fusion, reader_b, reader_a):
        simple.Delete(proxy)

if "spect" in directions:
    check.check(np.allclose(directions["spect"][:, 0], -directions["template"][:, 0]) and
                np.linalg.det(directions["spect"]) > 0 > np.linalg.det(directions["template"]),
                f"spm_SPECT's x axis is mirrored against spm_avg152T1's: "
                f"{directions['spect'].tolist()} vs {directions['template'].tolist()}")

# --- NaN, +-inf and every scalar type, on a small oblique grid with a negative spacing.
dims = (5, 4, 3)
direction = np.array([[0.0, -0.6, 0.8], [1.0, 0.0, 0.0], [0.0, 0.8, 0.6]])
for dtype in (np.float32, np.float64):
    values = rng.normal(0, 50, size=dims[::-1]).astype(dtype)
    flat = values.reshape(-1)
    flat[[0, 7, -1]] = np.nan
    flat[[1, 9]] = np.inf
    flat[2] = -np.inf
    flat[3] = -0.0
    flat[4] = np.finfo(dtype).max
    source = image_source(values.reshape(-1), dims, spacing=(0.5, -0.75, 2.0),
                          origin=(-12.5, 3.25, 40.0), name="special", direction=direction)
    image = fetch_image(source)
    for extension, options in EXTENSIONS:
        round_trip(f"special_{np.dtype(dtype).name}", source, image, "special", extension,
                   options, record="NaN/inf")
    simple.Delete(source)

for dtype in (np.uint8, np.int8, np.uint16, np.int16, np.uint32, np.int32, np.int64,
              np.uint64):
    info = np.iinfo(dtype)
    values = rng.integers(info.min, info.max, size=int(np.prod(dims)), dtype=dtype,
                          endpoint=True)
    values[0], values[1] = info.min, info.max
    source = image_source(values, dims, spacing=(0.5, 0.75, 2.0), origin=(1.0, 2.0, 3.0),
                          name="typed", direction=direction)
    image = fetch_image(source)
    for extension, options in EXTENSIONS:
        round_trip(f"typed_{np.dtype(dtype).name}", source, image, "typed", extension, options)
    simple.Delete(source)

# --- Upper-case extensions, through the writer proxy (ParaView's factory matches the lower
# case ones); the detached data file keeps the stem. Only those the reader reads back: it
# cannot read .MHA/.MHD (ITK's MetaImageIO) nor a mixed-case .Nii (niftilib).
values = rng.normal(size=int(np.prod(dims))).astype(np.float32)
source = image_source(values, dims, name="upper", direction=direction)
image = fetch_image(source)
for extension in (".NII.GZ", ".NII", ".NRRD", ".NHDR"):
    round_trip("Upper", source, image, "upper", extension, {})
simple.Delete(source)

groups = list(dict.fromkeys(group for group, _ in figures))
formats = list(dict.fromkeys(key for _, key in figures))
print("\nmax |voxel difference| / max physical position difference (mm), per format:")
print(f"{'format':14s}" + "".join(f"{group:>22s}" for group in groups))
for key in formats:
    cells = [figures.get((group, key)) for group in groups]
    print(f"{key:14s}" + "".join(f"{'-' if cell is None else f'{cell[0]:g} / {cell[1]:.2g}':>22s}"
                                 for cell in cells))

# --- The thesis-size fused volume (512 x 512 x 29) as .nii.gz: a figure, not a target here.
phantom = MultimodalHeadPhantom(Dimensions=[512, 512, 29], Spacing=[0.45, 0.45, 6.6])
fusion = InformationFusion(InputA=simple.OutputPort(phantom, 0),
                                  InputB=simple.OutputPort(phantom, 1))
fused = fetch_image(fusion)
path = os.path.join(out, "thesis_fused.nii.gz")
timings = []
for repeat in range(3):
    writer = simple.CreateWriter(path, fusion, ArrayName="Fused")
    start = time.perf_counter()
    writer.UpdatePipeline()
    timings.append(time.perf_counter() - start)
    simple.Delete(writer)
back = read_back(path)
identical, _, _ = voxel_difference(point_array(back, "thesis_fused"), point_array(fused, "Fused"))
check.check(identical, "thesis-size fused volume: the .nii.gz reads back to the same voxels")
print(f"\nwriting the {fused.GetDimensions()} fused volume as .nii.gz "
      f"({os.path.getsize(path) / 2**20:.1f} MiB): {min(timings):.3f} s best of 3 "
      f"({', '.join(f'{t:.3f}' for t in timings)} s)")

check.close()

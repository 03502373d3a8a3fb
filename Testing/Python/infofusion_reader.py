"""Helpers for the medical image reader's tests (test_reader_*.py): files written with numpy
and struct only (no ParaView writer, which would lose the direction), an independent NIfTI
header parser, and a child pvpython run for inputs that must fail without crashing.

Geometry convention, as ITK's and the reader's: LPS millimetres; `direction` is the 3x3
matrix whose column i is the direction of index axis i; arrays are indexed [z, y, x].
"""
import gzip
import os
import struct
import subprocess
import sys
import zlib

import numpy as np

LPS_FROM_RAS = np.diag([-1.0, -1.0, 1.0])

NIFTI_TYPES = {np.dtype(np.uint8): (2, 8), np.dtype(np.int16): (4, 16),
               np.dtype(np.int32): (8, 32), np.dtype(np.float32): (16, 32),
               np.dtype(np.float64): (64, 64), np.dtype(np.int8): (256, 8),
               np.dtype(np.uint16): (512, 16)}
NIFTI_DTYPES = {2: np.uint8, 4: np.int16, 8: np.int32, 16: np.float32, 64: np.float64,
                256: np.int8, 512: np.uint16, 768: np.uint32}
def rotation(ax_deg, az_deg):
    """A rotation about z, then about x: an oblique direction matrix."""
    a, b = np.radians(az_deg), np.radians(ax_deg)
    rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    rx = np.array([[1, 0, 0], [0, np.cos(b), -np.sin(b)], [0, np.sin(b), np.cos(b)]])
    return rx @ rz


# --- NIfTI -------------------------------------------------------------------------------

def nifti_header_bytes(shape_xyzt, dtype, spacing, origin_lps, direction_lps, slope=1.0,
                       inter=0.0, big_endian=False, dim5=1, datatype=None, magic=b"n+1\0"):
    """A NIfTI-1 header (348 bytes + 4 extension bytes) with the geometry as an sform."""
    e = ">" if big_endian else "<"
    code, bitpix = NIFTI_TYPES[np.dtype(dtype)] if datatype is None else (datatype, 8)
    h = bytearray(352)
    struct.pack_into(e + "i", h, 0, 348)
    dims = list(shape_xyzt) + [1] * (4 - len(shape_xyzt))
    rank = 5 if dim5 > 1 else (4 if dims[3] > 1 else 3)
    struct.pack_into(e + "8h", h, 40, rank, dims[0], dims[1], dims[2], dims[3], dim5, 1, 1)
    struct.pack_into(e + "hh", h, 70, code, bitpix)
    struct.pack_into(e + "8f", h, 76, 1.0, *spacing, 1.0, 1.0, 1.0, 1.0)
    struct.pack_into(e + "fff", h, 108, 352.0, slope, inter)
    h[123] = 10  # mm, s
    affine = LPS_FROM_RAS @ np.asarray(direction_lps) @ np.diag(spacing)
    offset = LPS_FROM_RAS @ np.asarray(origin_lps, dtype=float)
    struct.pack_into(e + "hh", h, 252, 0, 1)  # qform_code 0, sform_code 1 (scanner)
    for row in range(3):
        struct.pack_into(e + "4f", h, 280 + 16 * row, *affine[row], offset[row])
    h[344:348] = magic
    return bytes(h)


def write_nifti(path, volume, spacing, origin_lps, direction_lps, **header):
    """volume indexed [t?, z, y, x]; .gz in the name compresses it."""
    volume = np.asarray(volume)
    big = header.get("big_endian", False)
    shape = volume.shape[::-1]
    data = volume.astype(volume.dtype.newbyteorder(">" if big else "<")).tobytes()
    payload = nifti_header_bytes(shape, volume.dtype, spacing, origin_lps, direction_lps,
                                 **header) + data
    if path.lower().endswith(".gz"):
        payload = gzip.compress(payload)
    with open(path, "wb") as f:
        f.write(payload)


def read_nifti(path):
    """An independent parse of a NIfTI-1 file: header fields and raw voxels [z, y, x]."""
    opener = gzip.open if path.lower().endswith(".gz") else open
    with opener(path, "rb") as f:
        blob = f.read()
    e = "<" if struct.unpack("<i", blob[:4])[0] == 348 else ">"
    h = {"endian": e}
    h["dim"] = struct.unpack(e + "8h", blob[40:56])
    h["datatype"], h["bitpix"] = struct.unpack(e + "hh", blob[70:74])
    h["pixdim"] = struct.unpack(e + "8f", blob[76:108])
    h["vox_offset"], h["scl_slope"], h["scl_inter"] = struct.unpack(e + "fff", blob[108:120])
    h["qform_code"], h["sform_code"] = struct.unpack(e + "hh", blob[252:256])
    h["quatern"] = struct.unpack(e + "6f", blob[256:280])
    h["srow"] = np.array(struct.unpack(e + "12f", blob[280:328]), dtype=float).reshape(3, 4)
    nx, ny, nz = h["dim"][1:4]
    dtype = np.dtype(NIFTI_DTYPES[h["datatype"]]).newbyteorder(e)
    start = int(h["vox_offset"])
    raw = np.frombuffer(blob, dtype=dtype, count=nx * ny * nz, offset=start)
    return h, raw.reshape(nz, ny, nx)


def nifti_lps_geometry(h, use="sform"):
    """(spacing, origin, direction) in LPS from the sform or the qform, as ITK computes it."""
    spacing = np.abs(np.array(h["pixdim"][1:4], dtype=float))
    if use == "sform":
        affine = h["srow"][:, :3]
        offset = h["srow"][:, 3]
        direction = affine / np.linalg.norm(affine, axis=0)
    else:
        b, c, d, qx, qy, qz = h["quatern"]
        a = np.sqrt(max(0.0, 1.0 - (b * b + c * c + d * d)))
        r = np.array([[a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)],
                      [2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)],
                      [2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b]])
        qfac = -1.0 if h["pixdim"][0] < 0 else 1.0
        direction = r @ np.diag([1.0, 1.0, qfac])
        offset = np.array([qx, qy, qz], dtype=float)
    return spacing, LPS_FROM_RAS @ offset, LPS_FROM_RAS @ direction


# --- MetaImage and NRRD --------------------------------------------------------------------

def metaimage_header(volume, spacing, origin, direction, data_file="LOCAL", compressed_size=None,
                     element_type=None, channels=None):
    types = {np.dtype(np.int16): "MET_SHORT", np.dtype(np.uint8): "MET_UCHAR",
             np.dtype(np.float32): "MET_FLOAT", np.dtype(np.uint16): "MET_USHORT",
             np.dtype(np.float64): "MET_DOUBLE"}
    nz, ny, nx = volume.shape[-3:]
    lines = ["ObjectType = Image", "NDims = 3", "BinaryData = True",
             "BinaryDataByteOrderMSB = False",
             # MetaIO: each row of TransformMatrix is the direction of one index axis.
             "TransformMatrix = " + " ".join(repr(float(v)) for v in np.asarray(direction).T.ravel()),
             "Offset = " + " ".join(repr(float(v)) for v in origin),
             "ElementSpacing = " + " ".join(repr(float(v)) for v in spacing),
             f"DimSize = {nx} {ny} {nz}"]
    if channels:
        lines.append(f"ElementNumberOfChannels = {channels}")
    lines.append("ElementType = " + (element_type or types[volume.dtype]))
    if compressed_size is not None:
        lines += ["CompressedData = True", f"CompressedDataSize = {compressed_size}"]
    lines.append(f"ElementDataFile = {data_file}")
    return ("\n".join(lines) + "\n").encode()


def write_metaimage(path, volume, spacing, origin, direction, compress=False):
    """.mha: voxels after the header; .mhd: voxels in <stem>.raw beside it."""
    data = np.ascontiguousarray(volume).astype(volume.dtype.newbyteorder("<")).tobytes()
    if compress:
        data = zlib.compress(data)
    if path.endswith(".mhd"):
        raw = os.path.splitext(path)[0] + ".raw"
        with open(raw, "wb") as f:
            f.write(data)
        header = metaimage_header(volume, spacing, origin, direction, os.path.basename(raw),
                                  len(data) if compress else None)
        payload = header
    else:
        payload = metaimage_header(volume, spacing, origin, direction, "LOCAL",
                                   len(data) if compress else None) + data
    with open(path, "wb") as f:
        f.write(payload)


def nrrd_header(volume, spacing, origin, direction, encoding="raw", data_file=None, kinds=None,
                sizes=None):
    types = {np.dtype(np.int16): "short", np.dtype(np.uint8): "uchar",
             np.dtype(np.float32): "float", np.dtype(np.uint16): "ushort",
             np.dtype(np.float64): "double"}
    nz, ny, nx = volume.shape[-3:]
    axes = [np.asarray(direction)[:, i] * spacing[i] for i in range(3)]
    vectors = " ".join("(" + ",".join(repr(float(v)) for v in axis) + ")" for axis in axes)
    lines = ["NRRD0004", "# written by infofusion_reader.py", f"type: {types[volume.dtype]}",
             "dimension: 3", "space: left-posterior-superior",
             "sizes: " + (sizes or f"{nx} {ny} {nz}"), "space directions: " + vectors,
             "kinds: " + (kinds or "domain domain domain"), "endian: little",
             f"encoding: {encoding}",
             "space origin: (" + ",".join(repr(float(v)) for v in origin) + ")"]
    if data_file:
        lines.append(f"data file: {data_file}")
    return ("\n".join(lines) + "\n").encode()


def write_nrrd(path, volume, spacing, origin, direction, encoding="raw"):
    """.nrrd: voxels after a blank line; .nhdr: voxels in <stem>.raw beside it."""
    data = np.ascontiguousarray(volume).astype(volume.dtype.newbyteorder("<")).tobytes()
    if encoding == "gzip":
        data = gzip.compress(data)
    if path.endswith(".nhdr"):
        raw = os.path.splitext(path)[0] + (".raw.gz" if encoding == "gzip" else ".raw")
        with open(raw, "wb") as f:
            f.write(data)
        payload = nrrd_header(volume, spacing, origin, direction, encoding, os.path.basename(raw))
    else:
        payload = nrrd_header(volume, spacing, origin, direction, encoding) + b"\n" + data
    with open(path, "wb") as f:
        f.write(payload)


# --- Reading back ------------------------------------------------------------------------

def geometry(image):
    """(dimensions, spacing, origin, direction 3x3) of a vtkImageData."""
    m = image.GetDirectionMatrix()
    direction = np.array([[m.GetElement(r, c) for c in range(3)] for r in range(3)])
    return (tuple(image.GetDimensions()), np.array(image.GetSpacing()),
            np.array(image.GetOrigin()), direction)


def voxels(image, name):
    """The named point array as [z, y, x]."""
    from infofusion_testing import point_array

    nx, ny, nz = image.GetDimensions()
    return point_array(image, name).reshape(nz, ny, nx)


def open_image(simple, check, label, path, proxy="MedicalImageReader"):
    """Opens `path` with OpenDataFile, checks that it picks `proxy`, and returns its output."""
    from infofusion_testing import fetch_image

    reader = simple.OpenDataFile(path)
    check.check(reader is not None and reader.GetXMLName() == proxy,
                f"{label}: OpenDataFile picks {proxy}, not {reader.GetXMLName() if reader else None}")
    return fetch_image(reader)


def check_volume(check, label, image, array_name, dims, dtype, spacing, origin, direction,
                 atol=(1e-6, 1e-5, 1e-6)):
    """Checks an image read back against what was written: its dimensions, its spacing,
    origin and direction to within atol (one tolerance each), and the type of its array
    `array_name`. Returns that array as [z, y, x], or None (a failed check) when there is
    none."""
    got_dims, got_spacing, got_origin, got_direction = geometry(image)
    check.check(got_dims == tuple(dims), f"{label}: dimensions {got_dims}, expected {tuple(dims)}")
    check.check(np.allclose(got_spacing, spacing, atol=atol[0]),
                f"{label}: spacing {got_spacing}, expected {spacing}")
    check.check(np.allclose(got_origin, origin, atol=atol[1]),
                f"{label}: origin {got_origin}, expected {origin}")
    check.check(np.allclose(got_direction, direction, atol=atol[2]),
                f"{label}: direction {got_direction.tolist()}, expected {np.asarray(direction).tolist()}")
    try:
        got = voxels(image, array_name)
    except KeyError as error:
        check.check(False, f"{label}: {error}")
        return None
    check.check(got.dtype == dtype, f"{label}: type {got.dtype}, expected {np.dtype(dtype)}")
    return got


# --- Inputs that must fail: child pvpython runs, so that a crash is seen as one ---------

CHILD_FLAG = "--reader-child"


def add_child_arguments(parser):
    parser.add_argument(CHILD_FLAG, dest="reader_child", action="append", default=[],
                        help="(internal) 'open:<path>' (OpenDataFile) or 'proxy:<path>' "
                             "(MedicalImageReader(FileName=...)) to open in this child")


def child_main(args):
    """Runs in the child: opens each path in turn and reports, between markers on stdout and
    stderr, what came out. The markers let the parent tell which case printed what, and
    which one was running if the child died."""
    from paraview import simple, servermanager
    from vtkmodules.util import numpy_support

    simple.LoadPlugin(args.plugin, ns=globals())
    for index, entry in enumerate(args.reader_child):
        via, path = entry.split(":", 1)
        for stream in (sys.stdout, sys.stderr):
            print(f"@@CASE {index} BEGIN", file=stream, flush=True)
        if via == "open":
            reader = simple.OpenDataFile(path)
        else:
            reader = globals()["MedicalImageReader"](FileName=path)
        print("READER", reader.GetXMLName())
        reader.UpdatePipeline()
        image = servermanager.Fetch(reader)
        print("POINTS", image.GetNumberOfPoints())
        matrix = image.GetDirectionMatrix()
        print("GEOMETRY", *image.GetSpacing(), *image.GetOrigin(),
              *(matrix.GetElement(r, c) for r in range(3) for c in range(3)))
        scalars = image.GetPointData().GetScalars()
        if scalars is not None and scalars.GetNumberOfTuples():
            values = numpy_support.vtk_to_numpy(scalars)
            print("SUM", float(np.asarray(values, dtype=np.float64).sum()))
        simple.Delete(reader)
        for stream in (sys.stdout, sys.stderr):
            print(f"@@CASE {index} END", file=stream, flush=True)


def _split_cases(text):
    """{case index: text printed between its markers}, and the index that began last."""
    parts, current, last = {}, None, None
    for line in text.splitlines():
        if line.startswith("@@CASE "):
            _, index, what = line.split()
            current = int(index) if what == "BEGIN" else None
            if what == "BEGIN":
                last = current
                parts[current] = ""
            continue
        if current is not None:
            parts[current] += line + "\n"
    return parts, last


def run_children(script, args, entries, timeout=300):
    """Opens each (via, path) of `entries` in child pvpython runs of `script`. Returns, per
    entry, (crashed, stdout, stderr); after a crash the remaining entries go to a new child."""
    results = [None] * len(entries)
    start = 0
    while start < len(entries):
        command = [args.pvpython, "--force-offscreen-rendering", script, "--plugin", args.plugin,
                   "--data", args.data, "--output", args.output]
        for via, path in entries[start:]:
            command += [CHILD_FLAG, f"{via}:{path}"]
        done = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
        out_parts, last = _split_cases(done.stdout)
        err_parts, _ = _split_cases(done.stderr)
        finished = [i for i in out_parts if f"@@CASE {i} END" in done.stdout]
        for i in finished:
            results[start + i] = (False, out_parts[i], err_parts.get(i, ""))
        if done.returncode == 0 and len(finished) == len(entries) - start:
            break
        # The child died (or failed) inside case `last`: record it, go on after it.
        failed = last if last is not None and last not in finished else len(finished)
        results[start + failed] = (True, out_parts.get(failed, "") + done.stdout[-2000:],
                                   err_parts.get(failed, "") + done.stderr[-2000:])
        start += failed + 1
    return results

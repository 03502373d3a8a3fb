"""A deterministic fuzz smoke test of the medical image reader: small valid NIfTI, .nii.gz,
MetaImage (raw and zlib) and NRRD (raw and gzip) files, mutated at random (bytes, header
fields, numbers replaced by nan/inf/huge/negative values, cuts), each opened in child
pvpython runs. No case may crash the child; each must either read or report an error that
names its file; what does read must have finite, positive geometry."""
import gzip
import os
import random
import re
import shutil
import struct
import sys
import zlib
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from infofusion_testing import Checker, parse_args
from infofusion_reader import (add_child_arguments, child_main, metaimage_header,
                               nifti_header_bytes, nrrd_header, rotation, run_children)


def extra(parser):
    add_child_arguments(parser)
    parser.add_argument("--pvpython", default="pvpython", help="pvpython for the child runs")
    parser.add_argument("--cases", type=int, default=400, help="mutated files to try")
    parser.add_argument("--seed", type=int, default=5, help="the mutations' random seed")


args = parse_args(extra)
if args.reader_child:
    child_main(args)
    sys.exit(0)

check = Checker()
out = os.path.join(args.output, "inputs")
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)

volume = np.arange(24, dtype=np.int16).reshape(2, 3, 4)
spacing, origin, direction = (0.5, 0.75, 2.0), (1.0, 2.0, 3.0), rotation(10.0, 20.0)
packed = zlib.compress(volume.tobytes())
seeds = {
    ".nii": nifti_header_bytes((4, 3, 2), np.int16, spacing, origin, direction) + volume.tobytes(),
    ".mha": metaimage_header(volume, spacing, origin, direction) + volume.tobytes(),
    "z.mha": metaimage_header(volume, spacing, origin, direction, compressed_size=len(packed))
    + packed,
    ".nrrd": nrrd_header(volume, spacing, origin, direction) + b"\n" + volume.tobytes(),
    "z.nrrd": nrrd_header(volume, spacing, origin, direction, "gzip") + b"\n"
    + gzip.compress(volume.tobytes()),
}
# Offsets of NIfTI-1 fields: int16 (dims, datatype, bitpix, form codes) and float32.
NIFTI_SHORTS = [40, 42, 44, 46, 48, 50, 52, 54, 70, 72, 252, 254]
NIFTI_FLOATS = [76, 80, 84, 88, 92, 108, 112, 116] + list(range(256, 328, 4))
TOKENS = [b"0", b"-1", b"nan", b"inf", b"-inf", b"1e308", b"99999999999", b"2147483647",
          b"4294967296", b"", b" ", b"\n", b"\0", b"(", b")", b",", b"LIST", b"none", b"%d"]

rng = random.Random(args.seed)
entries = []
for index in range(args.cases):
    kind = rng.choice(sorted(seeds))
    blob = bytearray(seeds[kind])
    for _ in range(rng.randint(1, 5)):
        if len(blob) < 4:
            break
        roll = rng.random()
        if kind == ".nii" and roll < 0.5 and len(blob) >= 348:
            if rng.random() < 0.5:
                offset = rng.choice(NIFTI_SHORTS)
                struct.pack_into("<h", blob, offset, rng.choice([0, -1, 1, 2, 3, 4, 5, 7, 8, 77,
                                                                  128, 32767, -32768]))
            else:
                offset = rng.choice(NIFTI_FLOATS)
                struct.pack_into("<f", blob, offset, rng.choice(
                    [0.0, -1.0, -2.0, 1e-30, 1e30, 3e38, float("nan"), float("inf")]))
        elif roll < 0.3:
            blob[rng.randrange(len(blob))] = rng.randrange(256)
        elif roll < 0.55:
            numbers = [m.span() for m in re.finditer(rb"-?[0-9][0-9.e+-]*", bytes(blob[:600]))]
            if numbers:
                start, end = rng.choice(numbers)
                blob[start:end] = rng.choice(TOKENS)
        elif roll < 0.7:
            start = rng.randrange(len(blob))
            blob[start:start + rng.randint(0, 4)] = rng.choice(TOKENS)
        elif roll < 0.85:
            start = rng.randrange(len(blob))
            del blob[start:start + rng.randint(1, 24)]
        else:
            del blob[rng.randrange(len(blob)):]
    name = f"case{index:04d}{kind if kind.startswith('.') else kind[1:]}"
    if kind == ".nii" and rng.random() < 0.3:
        blob = bytearray(gzip.compress(bytes(blob)))
        if rng.random() < 0.3:
            del blob[rng.randrange(len(blob)):]
        name += ".gz"
    path = os.path.join(out, name.replace("z.", "_z."))
    with open(path, "wb") as f:
        f.write(bytes(blob))
    entries.append(("proxy", path))

script = os.path.abspath(__file__)
with ThreadPoolExecutor(max_workers=2) as pool:
    halves = list(pool.map(lambda part: run_children(script, args, part),
                           [entries[0::2], entries[1::2]]))
results = [None] * len(entries)
results[0::2], results[1::2] = halves

read = refused = 0
for (_, path), (crashed, stdout, stderr) in zip(entries, results):
    name = os.path.basename(path)
    check.check(not crashed, f"{name} does not crash the reader: {stdout[-300:]} {stderr[-1200:]}")
    if crashed:
        continue
    points = [int(line.split()[1]) for line in stdout.splitlines() if line.startswith("POINTS")]
    if points and points[0] > 0:
        read += 1
        check.check(points[0] <= 10 ** 7, f"{name}: a sane number of voxels ({points[0]})")
        geometry = [line.split()[1:] for line in stdout.splitlines() if line.startswith("GEOMETRY")]
        values = np.array([float(v) for v in geometry[0]]) if geometry else np.array([np.nan])
        check.check(values.size == 15 and np.all(np.isfinite(values)) and np.all(values[:3] > 0)
                    and abs(np.linalg.det(values[6:].reshape(3, 3))) > 1e-6,
                    f"{name}: finite geometry, positive spacing, invertible direction: {values}")
    else:
        refused += 1
        check.check(f"Cannot read '{path}'" in stderr,
                    f"{name}: an empty output comes with an error naming the file: "
                    f"{stderr[-600:]}")
print(f"{read} mutated files read, {refused} refused")
check.check(refused > args.cases // 4 and read > 0, "the mutations both break and spare files")
check.close()

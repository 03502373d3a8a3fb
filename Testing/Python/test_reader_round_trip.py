"""Round trip through every format the medical image reader opens: a small oblique int16
volume written with numpy/struct (no ParaView writer, which would drop the direction) as
.mha, .mhd + .raw, compressed .mha, .nrrd (raw and gzip), .nhdr + .raw, .nii, .nii.gz, and
read back with OpenDataFile: the same values, type, spacing, origin and direction."""
import os

import numpy as np

from infofusion_testing import Checker, fetch_image, load_plugin, parse_args
from infofusion_reader import (check_volume, open_image, rotation, write_metaimage, write_nifti,
                               write_nrrd)

args = parse_args()
simple = load_plugin(args, globals())
check = Checker()

rng = np.random.default_rng(20240613)
shape = (4, 5, 7)  # z, y, x: every axis a different length, so a swap shows
volume = rng.integers(-2000, 3000, size=shape).astype(np.int16)
spacing = (0.5, 0.75, 2.0)
origin = (1.25, -2.5, 3.75)
direction = rotation(25.0, -40.0)
assert abs(np.linalg.det(direction) - 1.0) < 1e-12


def expect(path, values, array_name, spacing=spacing, origin=origin, direction=direction):
    name = os.path.basename(path)
    image = open_image(simple, check, name, path)
    got = check_volume(check, name, image, array_name, values.shape[::-1], values.dtype, spacing,
                       origin, direction)
    if got is not None:
        check.check(got.shape == values.shape and np.allclose(got, values, atol=1e-4),
                    f"{name}: values differ (max {np.abs(got.astype(float) - values).max()})")


out = args.output
cases = [
    ("volume.mha", lambda p: write_metaimage(p, volume, spacing, origin, direction)),
    ("volume.mhd", lambda p: write_metaimage(p, volume, spacing, origin, direction)),
    ("zipped.mha", lambda p: write_metaimage(p, volume, spacing, origin, direction, compress=True)),
    ("volume.nrrd", lambda p: write_nrrd(p, volume, spacing, origin, direction)),
    ("zipped.nrrd", lambda p: write_nrrd(p, volume, spacing, origin, direction, "gzip")),
    ("detached.nhdr", lambda p: write_nrrd(p, volume, spacing, origin, direction)),
    ("volume.nii", lambda p: write_nifti(p, volume, spacing, origin, direction)),
    ("volume.nii.gz", lambda p: write_nifti(p, volume, spacing, origin, direction)),
    ("bigendian.nii", lambda p: write_nifti(p, volume, spacing, origin, direction,
                                            big_endian=True)),
    ("Upper.Case.NII.GZ", lambda p: write_nifti(p, volume, spacing, origin, direction)),
]
for file_name, write in cases:
    path = os.path.join(out, file_name)
    write(path)
    stem = file_name
    for extension in (".nii.gz", ".NII.GZ", ".nii", ".mha", ".mhd", ".nrrd", ".nhdr"):
        if stem.endswith(extension):
            stem = stem[: -len(extension)]
            break
    expect(path, volume, stem)

# Other native types stay native.
for dtype in (np.uint8, np.uint16, np.float32):
    typed = (volume.astype(np.float64) / 7.0 if dtype == np.float32 else
             np.abs(volume) % (250 if dtype == np.uint8 else 60000)).astype(dtype)
    path = os.path.join(out, f"typed_{np.dtype(dtype).name}.nrrd")
    write_nrrd(path, typed, spacing, origin, direction)
    expect(path, typed, f"typed_{np.dtype(dtype).name}")
    path = os.path.join(out, f"typed_{np.dtype(dtype).name}.nii")
    write_nifti(path, typed, spacing, origin, direction)
    expect(path, typed, f"typed_{np.dtype(dtype).name}")

# NIfTI scaling: int16 with slope and intercept becomes float raw * slope + inter.
path = os.path.join(out, "scaled.nii.gz")
write_nifti(path, volume, spacing, origin, direction, slope=0.25, inter=-3.5)
expect(path, (volume.astype(np.float32) * 0.25 - 3.5).astype(np.float32), "scaled")

# A 4-D NIfTI gives its first volume (with a warning; test_reader_bad_input checks it).
series = np.stack([volume, volume // 2, -volume])
path = os.path.join(out, "timeseries.nii")
write_nifti(path, series, spacing, origin, direction)
expect(path, volume, "timeseries")

# Reading a second file with the same reader replaces the first completely.
reader = simple.OpenDataFile(os.path.join(out, "volume.mha"))
fetch_image(reader)
reader.FileName = os.path.join(out, "typed_uint8.nii")
image = fetch_image(reader)
names = [image.GetPointData().GetArrayName(i) for i in range(image.GetPointData().GetNumberOfArrays())]
check.check(names == ["typed_uint8"], f"a new FileName gives only its array: {names}")

check.close()

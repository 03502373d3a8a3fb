"""DICOM series through the medical image reader. WriteDicomSeriesFixture (ITK GDCMImageIO)
wrote an oblique 6-slice int16 series whose file names run against the slice positions, and
a folder holding a 3-slice and a 5-slice series; geometry.txt says what must come back."""
import os
import shutil

import numpy as np

from infofusion_testing import Checker, load_plugin, parse_args
from infofusion_reader import check_volume, open_image


def extra(parser):
    parser.add_argument("--dicom", required=True, help="folder WriteDicomSeriesFixture wrote")


args = parse_args(extra)
simple = load_plugin(args, globals())
check = Checker()

expected = {}
with open(os.path.join(args.dicom, "geometry.txt")) as f:
    for line in f:
        key, *values = line.split()
        if key != "value":
            expected[key] = np.array([float(v) for v in values])
dims = tuple(int(v) for v in expected["dimensions"])
spacing = expected["spacing"]
origin = expected["origin"]
direction = expected["direction"].reshape(3, 3)
k, j, i = np.meshgrid(np.arange(dims[2]), np.arange(dims[1]), np.arange(dims[0]), indexing="ij")
values = (100 * k + 10 * j + i - 250).astype(np.int16)


def check_series(label, path, array_name, slices, offset=0, proxy="MedicalImageReader"):
    image = open_image(simple, check, label, path, proxy)
    got = check_volume(check, label, image, array_name, (dims[0], dims[1], slices), np.int16,
                       spacing, origin, direction, atol=(1e-4, 1e-4, 1e-5))
    if got is not None:
        check.check(np.array_equal(got, values[:slices] + offset),
                    f"{label}: values in slice-position order (first voxel of each slice: "
                    f"{got[:, 0, 0].tolist()})")


series = os.path.join(args.dicom, "series")
check_series("folder", series, "series", dims[2])
check_series("folder/", series + os.sep, "series", dims[2])
# One file of the series (its names carry no .dcm, which ParaView's own reader would take).
check_series("one file", os.path.join(series, "IM0002"), "series", dims[2])
# Two series side by side: the larger one is read (with a warning).
check_series("two series", os.path.join(args.dicom, "two_series"), "two_series", 5)
# A file of the smaller series picks that series.
check_series("file of the smaller series", os.path.join(args.dicom, "two_series", "A0001"),
             "two_series", 3, offset=1000)

# .dcm files: ParaView's own DICOM readers claim the extension; the plugin's
# DICOMITKSeriesReader comes first and reads the whole series with its geometry.
named = os.path.join(args.output, "dcm_series")
shutil.rmtree(named, ignore_errors=True)
os.makedirs(named)
for name in sorted(os.listdir(series)):
    shutil.copy(os.path.join(series, name), os.path.join(named, name + ".dcm"))
check_series(".dcm file", os.path.join(named, "IM0004.dcm"), "dcm_series", dims[2],
             proxy="DICOMITKSeriesReader")
check_series("folder of .dcm files", named, "dcm_series", dims[2])

check.close()

"""The medical image reader on the real volumes in shared/data, checked against an
independent parse of each NIfTI header and its raw voxels (gzip + struct + numpy)."""
import os

import numpy as np

from infofusion_testing import Checker, load_plugin, parse_args, require_data
from infofusion_reader import geometry, nifti_lps_geometry, open_image, read_nifti, voxels

args = parse_args()
require_data(args, "stroke_T1.nii.gz",
             "stroke_T2.nii.gz",
             "stroke_FLAIR.nii.gz",
             "spm_avg152T1.nii.gz",
             "spm_SPECT.nii.gz",
             "invesalius_cranium_CT.nii.gz")
simple = load_plugin(args, globals())
check = Checker()


def open_volume(name):
    path = os.path.join(args.data, name + ".nii.gz")
    image = open_image(simple, check, name, path)
    header, raw = read_nifti(path)
    return image, header, raw


def check_geometry(name, image, header):
    dims, spacing, origin, direction = geometry(image)
    expected = header["dim"][1:4]
    check.check(dims == tuple(expected), f"{name}: dimensions {dims}, header {expected}")
    forms = [form for form, code in (("sform", header["sform_code"]),
                                     ("qform", header["qform_code"])) if code > 0]
    for form in forms:
        e_spacing, e_origin, e_direction = nifti_lps_geometry(header, form)
        check.check(np.allclose(spacing, e_spacing, atol=1e-5),
                    f"{name}: spacing {spacing} vs {form} {e_spacing}")
        check.check(np.allclose(origin, e_origin, atol=1e-3),
                    f"{name}: origin {origin} vs {form} {e_origin}")
        check.check(np.allclose(direction, e_direction, atol=1e-4),
                    f"{name}: direction {direction.tolist()} vs {form} {e_direction.tolist()}")
    return direction


# stroke_T1: uint8, 1 mm, oblique.
image, header, raw = open_volume("stroke_T1")
direction = check_geometry("stroke_T1", image, header)
check.check(image.GetDimensions() == (124, 160, 140), "stroke_T1 is 124x160x140")
check.check(np.allclose(image.GetSpacing(), 1.0), "stroke_T1 has 1 mm spacing")
check.check(np.abs(direction - np.eye(3)).max() > 0.05, "stroke_T1's direction is oblique")
check.check(abs(np.linalg.det(direction) - 1.0) < 1e-4 or abs(np.linalg.det(direction) + 1) < 1e-4,
            "stroke_T1's direction is orthonormal")
scalars = image.GetPointData().GetScalars()
check.check(scalars is not None and scalars.GetName() == "stroke_T1",
            f"the point array is named after the file: {scalars and scalars.GetName()}")
check.check(scalars.GetDataTypeAsString() == "unsigned char",
            f"stroke_T1 stays uint8: {scalars.GetDataTypeAsString()}")
check.check(np.array_equal(voxels(image, "stroke_T1"), raw), "stroke_T1 voxels equal the raw bytes")

# stroke_T2: uint8 on disk with scl_slope ~2.008: float values raw * slope + inter.
image, header, raw = open_volume("stroke_T2")
check_geometry("stroke_T2", image, header)
slope, inter = header["scl_slope"], header["scl_inter"]
check.check(abs(slope - 2.008) < 1e-3, f"stroke_T2's header slope is ~2.008 ({slope})")
values = voxels(image, "stroke_T2")
check.check(values.dtype == np.float32, f"stroke_T2 is float once scaled: {values.dtype}")
expected = raw.astype(np.float64) * slope + inter
check.check(np.allclose(values, expected, rtol=1e-6, atol=1e-4),
            f"stroke_T2 = raw * slope + inter (max error {np.abs(values - expected).max()})")
check.check(np.any(np.abs(values - np.round(values)) > 0.01), "stroke_T2's values are scaled")

# spm_avg152T1: uint8 with slope 1/255; spm_SPECT: big-endian int16, x mirrored.
t1, t1_header, t1_raw = open_volume("spm_avg152T1")
t1_direction = check_geometry("spm_avg152T1", t1, t1_header)
t1_values = voxels(t1, "spm_avg152T1")
check.check(np.allclose(t1_values, t1_raw * t1_header["scl_slope"] + t1_header["scl_inter"],
                        atol=1e-6), "spm_avg152T1 = raw * slope + inter")
spect, spect_header, spect_raw = open_volume("spm_SPECT")
spect_direction = check_geometry("spm_SPECT", spect, spect_header)
spect_values = voxels(spect, "spm_SPECT")
check.check(spect_header["endian"] == ">", "spm_SPECT is stored big-endian")
check.check(spect_values.dtype == np.int16, f"spm_SPECT stays int16: {spect_values.dtype}")
check.check(np.array_equal(spect_values, spect_raw.astype(np.int16)),
            "spm_SPECT voxels equal the raw big-endian int16")
check.check(spect_direction[0, 0] * t1_direction[0, 0] < 0 and
            np.allclose(spect_direction[1:, 1:], t1_direction[1:, 1:]),
            f"spm_SPECT's x is mirrored against spm_avg152T1 ({spect_direction[0, 0]} vs "
            f"{t1_direction[0, 0]})")
# Both cover the same box: SPECT's first x voxel is where T1's last one is.
t1_far_x = np.array(t1.GetOrigin()) + t1_direction @ (np.array(t1.GetSpacing()) *
                                                      np.array([90, 0, 0]))
check.check(np.allclose(spect.GetOrigin(), t1_far_x, atol=1e-3),
            f"spm_SPECT's origin {spect.GetOrigin()} is spm_avg152T1's far x corner {t1_far_x}")

# The CT: int16 Hounsfield units, anisotropic.
ct, ct_header, ct_raw = open_volume("invesalius_cranium_CT")
check_geometry("invesalius_cranium_CT", ct, ct_header)
ct_values = voxels(ct, "invesalius_cranium_CT")
check.check(ct_values.dtype == np.int16, f"the CT stays int16: {ct_values.dtype}")
check.check((int(ct_values.min()), int(ct_values.max())) == (-1024, 2986),
            f"the CT spans -1024..2986 HU: {ct_values.min()}..{ct_values.max()}")
check.check(np.allclose(ct.GetSpacing(), (0.9570312, 0.9570312, 1.5), atol=1e-5),
            f"the CT spacing: {ct.GetSpacing()}")

# The header is read in RequestInformation, the voxels only in RequestData.
from vtkmodules.vtkCommonDataModel import vtkDataObject  # noqa: E402
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp  # noqa

reader = MedicalImageReader(FileName=os.path.join(args.data, "stroke_FLAIR.nii.gz"))  # noqa: F821
algorithm = reader.GetClientSideObject()
algorithm.UpdateInformation()
info = algorithm.GetOutputInformation(0)
check.check(tuple(info.Get(sddp.WHOLE_EXTENT())) == (0, 123, 0, 159, 0, 139),
            f"stroke_FLAIR's whole extent after RequestInformation: {info.Get(sddp.WHOLE_EXTENT())}")
check.check(np.allclose(info.Get(vtkDataObject.DIRECTION()), geometry(image)[3].ravel(), atol=1e-6),
            "RequestInformation publishes the direction (stroke_FLAIR shares stroke_T2's grid)")
check.check(algorithm.GetOutputDataObject(0).GetNumberOfPoints() == 0,
            "no voxels are read before RequestData")
reader.UpdatePipeline()
check.check(reader.GetDataInformation().GetExtent() == (0, 123, 0, 159, 0, 139),
            f"stroke_FLAIR's extent: {reader.GetDataInformation().GetExtent()}")
check.check(reader.PointData["stroke_FLAIR"].GetRange()[1] > 0, "stroke_FLAIR has data")

check.close()

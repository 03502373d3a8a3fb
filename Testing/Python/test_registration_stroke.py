"""Known-transform recovery on real data: fixed = stroke T1 (oblique direction, read by the
plugin's reader); moving = stroke FLAIR (same grid as T1, so aligned with it) resampled
in this test through a known rigid and a known affine transform onto a grid of its own
(other spacing, axis-aligned direction). After registration the target registration error
over the brain voxels (T1 > 0) must be below 1 mm on average and 2 mm at most. The fused
output must then need no resampling (ResampledB = 0)."""
import os

import numpy as np

from infofusion_testing import fetch_image, field_value
from infofusion_registration import (moving_image, register, report_run, rotation, start_pair_test,
                                     target_registration_error, transform_about)

args, simple, check, (t1_reader, t1), (_, flair) = start_pair_test(
    globals(), "stroke_T1.nii.gz", "stroke_FLAIR.nii.gz")
brain = t1.points(t1.values > 0)
centre = t1.centre()

SETTINGS = dict(Levels=3, Iterations=100, MetricBins=50, SamplingPercentage=5.0)

cases = {
    "Rigid": transform_about(rotation(6.0, -5.0, 4.0), (7.0, -5.0, 6.0), centre),
    "Affine": transform_about(
        rotation(-4.0, 5.0, -6.0) @ np.array([[1.04, 0.03, 0.0], [0.0, 0.97, -0.02], [0.02, 0.0, 1.03]]),
        (-6.0, 4.0, 5.0), centre),
}

for kind, truth in cases.items():
    moving = moving_image(flair, truth, spacing=(1.1, 1.0, 1.2))
    moving_source = moving.source()
    run = register(MultimodalRegistration, t1_reader, moving_source, TransformType=kind, **SETTINGS)
    registration, estimated = run[0], run[2]
    error = target_registration_error(estimated, truth, brain)
    start_error = target_registration_error(np.eye(4), truth, brain)
    report_run(check, kind, f"moving grid {moving.dims} spacing {tuple(moving.spacing)}; TRE before "
               f"mean {start_error.mean():.2f} max {start_error.max():.2f} mm; after mean "
               f"{error.mean():.3f} mm, max {error.max():.3f} mm", run, t1)
    check.check(error.mean() < 1.0, f"{kind}: mean TRE {error.mean():.3f} mm >= 1 mm")
    check.check(error.max() < 2.0, f"{kind}: max TRE {error.max():.3f} mm >= 2 mm")

    if kind == "Rigid":
        # The registered FLAIR goes straight into the fusion: same grid, no resampling.
        fusion = InformationFusion(InputA=t1_reader, InputB=registration)
        fused = fetch_image(fusion)
        check.check(field_value(fused, "ResampledB") == 0, "fusion resampled the registration output")
        measures = InformationMeasures(InputA=t1_reader, InputB=registration)
        measured = fetch_image(measures)
        resampled = measured.GetFieldData().GetArray("ResampledB")
        check.check(resampled is None or resampled.GetTuple1(0) == 0,
                    "measures resampled the registration output")
        # Registration raises the mutual information with T1 towards that of the truly
        # aligned FLAIR.
        aligned = fetch_image(InformationMeasures(
            InputA=t1_reader, InputB=simple.OpenDataFile(os.path.join(args.data, "stroke_FLAIR.nii.gz"))))
        mi_registered = field_value(measured, "MI_AB")
        mi_aligned = field_value(aligned, "MI_AB")
        print(f"MI(T1; registered FLAIR) = {mi_registered:.4f} bits, MI(T1; FLAIR) = {mi_aligned:.4f} bits")
        check.check(mi_registered > 0.9 * mi_aligned, "registered MI far below the aligned MI")
        simple.Delete(fusion)
    simple.Delete(registration)

check.close()

"""Structure versus function: fixed = spm_avg152T1, moving = spm_PET (the same MNI space, 2 mm
voxels) resampled in this test through a known rigid transform onto a grid of its own.

The two SPM templates are not aligned to the millimetre under mutual information:
registering the untransformed PET to the T1 (same grid, identity expected) settles
(-1.3, +1.0, -1.9) mm away, whatever the bins, levels or sampling, so the absolute error
against the known transform cannot drop below about 2.5 mm. This is the data, not the
settings (measured with the filter and with a C++ copy of its ITK set-up, issue 3's note):
  - identity-pair mean error from identity, Rigid / Affine: 2.48-2.79 / 2.55-2.87 mm for
    MetricBins 16-64, SamplingPercentage 20-100 (also dense, every voxel), finest sigma
    0, 1 or 2 voxels, Levels 1-4, Geometry, Moments or no initialization; a fixed mask
    T1 > 0.1, 0.3 or 0.5 gives 2.2-2.8 / 3.1-4.3 mm; against this test's known transform
    none falls below 2 mm for both types (best 2.24 Rigid, 2.13 Affine);
  - the dense Mattes MI (32 bins, every voxel) is higher at the optimum than at identity
    (0.910 vs 0.856), and so is ITK's JointHistogramMutualInformation metric (1.415 vs
    1.374);
  - exchanging fixed and moving reverses the offset, (+1.5, -1.0, +1.6) mm;
  - with the same settings the avg152T2 and avg152PD templates register to the T1 within
    0.53 mm mean of identity (Rigid; T2 Affine 0.90 mm), so the settings find the MNI
    alignment where the pair has it.
Regular sampling stops at 1.5 mm on the identity pair only by chance (its dense MI is lower
than the optimum's) and gives 2.5 mm against the known transform. The test therefore checks
  - recovery of the known transform relative to the pair's own optimum T0 (the
    registration of the untransformed pair): mean error below 1 mm, max below 2 mm;
  - the absolute error against the known transform: mean below 3 mm (what holds),
over the head voxels (T1 > 0.1; the template's background is not 0, so T1 > 0 is the
whole box)."""

import numpy as np

from infofusion_registration import (apply, pet_moved, register, report_run, start_pair_test,
                                     target_registration_error)

args, simple, check, (t1_reader, t1), (pet_reader, pet) = start_pair_test(
    globals(), "spm_avg152T1.nii.gz", "spm_PET.nii.gz")
head = t1.points(t1.values > 0.1)
box = t1.points()
print(f"T1 > 0.1 on {len(head)} of {t1.values.size} voxels")
SETTINGS = dict(TransformType="Rigid", Levels=3, Iterations=200, MetricBins=32,
                SamplingPercentage=20.0)

_, own, optimum, seconds = register(MultimodalRegistration, t1_reader, pet_reader, **SETTINGS)
offset = target_registration_error(optimum, np.eye(4), head)
print(f"PET untransformed: optimum {np.round(optimum[:3, 3], 2)} mm translation, "
      f"{offset.mean():.3f} mm mean from identity; {seconds:.1f} s")

truth, moving = pet_moved(t1, pet)
run = register(MultimodalRegistration, t1_reader, moving.source(), **SETTINGS)
estimated = run[2]
expected = truth @ optimum
relative = np.linalg.norm(apply(estimated, head) - apply(expected, head), axis=1)
absolute = target_registration_error(estimated, truth, head)
start = target_registration_error(np.eye(4), truth, head)
whole = target_registration_error(estimated, truth, box)
report_run(check, "PET", f"TRE before mean {start.mean():.2f} max {start.max():.2f} mm; after, against "
           f"the known transform: mean {absolute.mean():.3f} max {absolute.max():.3f} mm (whole box "
           f"mean {whole.mean():.3f}); against known transform x own optimum: mean "
           f"{relative.mean():.3f} max {relative.max():.3f} mm", run, t1)
check.check(relative.mean() < 1.0, f"PET: mean error to the pair's optimum {relative.mean():.3f} mm >= 1")
check.check(relative.max() < 2.0, f"PET: max error to the pair's optimum {relative.max():.3f} mm >= 2")
check.check(absolute.mean() < 3.0, f"PET: mean TRE {absolute.mean():.3f} mm >= 3 mm")
check.close()

"""A doubtful registration says so (issue 19): a vtkWarningMacro and the field data
RegistrationWarning, empty when the result is not doubtful.
  - Iterations 1: every level stops at its iteration limit;
  - a volume registered to itself: the final metric is hardly better than the
    initialization's (the images were aligned already);
  - the PET moved by a known transform, registered with the defaults: no warning, and
    the orientation search keeps the start (an aligned orientation must not be turned).
Uses spm_avg152T1 and spm_PET (91 x 109 x 91, 2 mm)."""
from infofusion_testing import MessageCapture, fetch_image
from infofusion_registration import pet_moved, start_pair_test, target_registration_error, transform_of

args, simple, check, (t1_reader, t1), (_, pet) = start_pair_test(
    globals(), "spm_avg152T1.nii.gz", "spm_PET.nii.gz")
truth, moved = pet_moved(t1, pet)
moving = moved.source()
head = t1.points(t1.values > 0.1)


def field(output, name):
    array = output.GetFieldData().GetAbstractArray(name)
    return array.GetValue(0) if hasattr(array, "GetValue") else array.GetTuple1(0)


def run(label, fixed, moving_image, **properties):
    registration = MultimodalRegistration(FixedImage=fixed, MovingImage=moving_image,  # noqa: F821
                                          **properties)
    with MessageCapture() as capture:
        output = fetch_image(registration)
    warning = field(output, "RegistrationWarning")
    print(f"{label}: iterations {field(output, 'IterationsPerLevel')}; metric "
          f"{field(output, 'MetricValue'):.5f}, initialization's {field(output, 'InitialMetricValue'):.5f}"
          f"\n  search: {field(output, 'OrientationSearch')}\n  RegistrationWarning: {warning!r}\n"
          f"  messages: {capture.output.strip()[:300]!r}")
    return output, warning, capture.output


_, warning, messages = run("Iterations 1", t1_reader, moving, Iterations=1)
check.check("Every level stopped at its iteration limit (1)" in warning,
            "Iterations 1: no iteration-limit warning in RegistrationWarning")
check.check("Doubtful registration" in messages and "iteration limit" in messages,
            "Iterations 1: no vtkWarningMacro")

_, warning, messages = run("T1 onto itself", t1_reader, t1_reader)
check.check("hardly better than the initialization's" in warning,
            "T1 onto itself: no hardly-better warning in RegistrationWarning")
check.check("Doubtful registration" in messages, "T1 onto itself: no vtkWarningMacro")
check.check("iteration limit" not in warning, "T1 onto itself: an iteration-limit warning")

output, warning, messages = run("PET, known transform, defaults", t1_reader, moving)
check.check(warning == "", f"PET: a good registration is called doubtful: {warning!r}")
check.check("Doubtful" not in messages, "PET: a warning was printed")
check.check(field(output, "OrientationSearch").startswith("kept the start"),
            "PET: the orientation search turned an aligned orientation")
error = target_registration_error(transform_of(output), truth, head)
print(f"PET defaults: error against the known transform mean {error.mean():.3f} mm, max {error.max():.3f} mm")
check.check(error.mean() < 3.0, f"PET defaults: mean error {error.mean():.3f} mm >= 3 mm")
check.close()

"""The real-data table's pairs (issues 11 and 19), as test_real_data_table.py and
contact_sheet_auto.py fuse them: stroke T1 / FLAIR, spm_avg152T1 / spm_PET, spm_avg152T1 /
spm_SPECT (SPECT is stored x-mirrored: B is resampled onto A's grid), the porcine CT / T2
of two scanners (the T2 registered onto the CT by MultimodalRegistration with its
defaults first: the pair is not registered, and the T2 is labelled head-first where the CT
is feet-first) and the default phantom (CT / MR-T1). Not a test by itself."""
import os

# (label, file of A, file of B) in ../shared/data; None, None: the phantom's CT and MR-T1.
PAIRS = [("stroke T1 / FLAIR", "stroke_T1.nii.gz", "stroke_FLAIR.nii.gz"),
         ("avg152T1 / PET", "spm_avg152T1.nii.gz", "spm_PET.nii.gz"),
         ("avg152T1 / SPECT", "spm_avg152T1.nii.gz", "spm_SPECT.nii.gz"),
         ("porcine CT / T2", "porcine_CT.nii.gz", "porcine_T2.nii.gz"),
         ("phantom CT / MR", None, None)]

# Pairs from two scanners: B is registered onto A (defaults) before the fusion.
REGISTERED = {"porcine CT / T2"}


def pair_files():
    """The files of ../shared/data that the pairs read (for require_data)."""
    return sorted({name for _, a, b in PAIRS for name in (a, b) if name})


def open_pair(simple, data, file_a, file_b, phantom, label=None, register=None):
    """The pair's two inputs: the files' readers (B registered onto A by `register`, the
    plugin's MultimodalRegistration, for the pairs of REGISTERED), or the phantom's output
    ports 0 and 1."""
    if file_a:
        a = simple.OpenDataFile(os.path.join(data, file_a))
        b = simple.OpenDataFile(os.path.join(data, file_b))
        if label in REGISTERED:
            b = register(FixedImage=a, MovingImage=b)
        return a, b
    return simple.OutputPort(phantom, 0), simple.OutputPort(phantom, 1)


def is_ct_mr(label):
    """The pairs whose A is a CT in Hounsfield units and B an MR (issue 19's figures)."""
    return label == "porcine CT / T2"

"""The real-data table's pairs (issue 11), as test_real_data_table.py and
contact_sheet_auto.py fuse them: stroke T1 / FLAIR, spm_avg152T1 / spm_PET,
spm_avg152T1 / spm_SPECT (SPECT is stored x-mirrored: B is resampled onto A's grid) and
the default phantom (CT / MR-T1). Not a test by itself."""
import os

# (label, file of A, file of B) in ../shared/data; None, None: the phantom's CT and MR-T1.
PAIRS = [("stroke T1 / FLAIR", "stroke_T1.nii.gz", "stroke_FLAIR.nii.gz"),
         ("avg152T1 / PET", "spm_avg152T1.nii.gz", "spm_PET.nii.gz"),
         ("avg152T1 / SPECT", "spm_avg152T1.nii.gz", "spm_SPECT.nii.gz"),
         ("phantom CT / MR", None, None)]


def pair_files():
    """The files of ../shared/data that the pairs read (for require_data)."""
    return sorted({name for _, a, b in PAIRS for name in (a, b) if name})


def open_pair(simple, data, file_a, file_b, phantom):
    """The pair's two inputs: the files' readers, or the phantom's output ports 0 and 1."""
    if file_a:
        return (simple.OpenDataFile(os.path.join(data, file_a)),
                simple.OpenDataFile(os.path.join(data, file_b)))
    return simple.OutputPort(phantom, 0), simple.OutputPort(phantom, 1)

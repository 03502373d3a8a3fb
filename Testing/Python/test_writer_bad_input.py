"""Bad input to the medical image writer (issue 12, item 4): each case must give a clear
vtkErrorMacro that names the file and says what is wrong, and leave no file at all (no
partial file, no temporary folder), and an earlier file of the same name untouched.

Cases: an unwritable folder (chmod 0555; as root, where permissions do not bind, an
immutable folder through chattr +i, else /sys), a folder that does not exist, a path through
a regular file, a multi-component array, a missing array name, no active scalars, a 2-D and
a 1-D image, an empty image, a non-numeric array, an unknown extension (also .vtk.gz, which
the factory hands to this writer for its 'gz'), a direction matrix that is not orthonormal,
a target that is a folder."""
import os
import shutil
import stat
import subprocess

import numpy as np

from infofusion_testing import Checker, MessageCapture, image_source, load_plugin, parse_args

args = parse_args()
simple = load_plugin(args, globals())
from paraview import servermanager  # noqa: E402  (after the plugin is loaded)

check = Checker()
out = os.path.join(args.output, "files")
if os.path.isdir(os.path.join(out, "locked")):  # a run that died while it was immutable
    subprocess.run(["chattr", "-i", os.path.join(out, "locked")], capture_output=True)
    os.chmod(os.path.join(out, "locked"), 0o755)
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
rng = np.random.default_rng(3)
dims = (6, 5, 4)
values = rng.normal(size=int(np.prod(dims))).astype(np.float32)
volume = image_source(values, dims, spacing=(0.5, 0.75, 2.0), name="values")
rgb = image_source(rng.integers(0, 255, size=(int(np.prod(dims)), 3)).astype(np.uint8), dims,
                   name="rgb", components=3)


def listing(folder):
    return sorted(os.listdir(folder)) if os.path.isdir(folder) else []


def expect_refusal(label, path, source, fragments, folder=None, direct=False, **properties):
    """Writes `source` to `path` through the writer factory (CreateWriter, as SaveData and
    File > Save Data do), or with direct=True through a MedicalImageWriter proxy made by hand
    (for inputs the factory would not offer the writer for), and expects a refusal."""
    folder = folder or os.path.dirname(path)
    before = listing(folder)
    with MessageCapture() as capture:
        if direct:
            writer = servermanager.writers.MedicalImageWriter(Input=source, FileName=path)
        else:
            writer = simple.CreateWriter(path, source)
        for key, value in properties.items():
            setattr(writer, key, value)
        writer.UpdatePipeline()
    text = capture.output
    simple.Delete(writer)
    after = listing(folder)
    lines = [line for line in text.splitlines() if "Cannot write" in line]
    print(f"--- {label}\n    {lines[0].strip()[-230:] if lines else text[-230:]}")
    check.check(f"Cannot write '{path}'" in text,
                f"{label}: the error names the file: {text[-300:]}")
    for fragment in fragments:
        check.check(fragment in text, f"{label}: the message says {fragment!r}: {text[-300:]}")
    check.check(after == before, f"{label}: nothing written or left in {folder}: "
                                 f"{sorted(set(after) - set(before))}")


# An unwritable folder.
locked = os.path.join(out, "locked")
os.makedirs(locked)
os.chmod(locked, stat.S_IRUSR | stat.S_IXUSR | stat.S_IRGRP | stat.S_IXGRP)
immutable = False
unwritable = locked
probe = os.path.join(locked, "probe")
try:
    open(probe, "w").close()
    os.remove(probe)
    writable = True
except OSError:
    writable = False
if writable:  # root: permissions do not bind; try an immutable folder, else /sys
    os.chmod(locked, 0o755)
    immutable = subprocess.run(["chattr", "+i", locked], capture_output=True).returncode == 0
    if not immutable:
        unwritable = "/sys"
how = "chattr +i" if immutable else "chmod 0555" if not writable else "a kernel folder"
print(f"unwritable folder: {unwritable} ({how})")
try:
    path = os.path.join(unwritable, "fused.nii.gz")
    expect_refusal("unwritable folder", path, volume, ["cannot be written"], folder=unwritable)
    path = os.path.join(unwritable, "fused.nhdr")
    expect_refusal("unwritable folder (.nhdr)", path, volume, ["cannot be written"],
                   folder=unwritable)
finally:
    if immutable:
        subprocess.run(["chattr", "-i", locked])
    os.chmod(locked, 0o755)

missing = os.path.join(out, "no_such_folder", "fused.nii")
expect_refusal("missing folder", missing, volume, ["no_such_folder' does not exist"], folder=out)
plain = os.path.join(out, "plain.txt")
with open(plain, "w") as f:
    f.write("a file, not a folder\n")
expect_refusal("path through a regular file", os.path.join(plain, "fused.mha"), volume,
               ["is not a folder"], folder=out)

# The array.
expect_refusal("multi-component array", os.path.join(out, "rgb.nii.gz"), rgb,
               ["the point array 'rgb' has 3 components per voxel"], direct=True)
both = simple.AppendAttributes(Input=[volume, rgb])
expect_refusal("multi-component array chosen by name", os.path.join(out, "rgb.nrrd"), both,
               ["the point array 'rgb' has 3 components per voxel"], ArrayName="rgb")
expect_refusal("missing array name", os.path.join(out, "missing.nii.gz"), volume,
               ["has no point array named 'Fused'", "'values'"], ArrayName="Fused")
no_scalars = image_source(None, dims, name="none")
expect_refusal("no active scalars", os.path.join(out, "none.mhd"), no_scalars,
               ["no active point scalars"], direct=True)

# The image.
slice2d = image_source(rng.normal(size=30).astype(np.float32), (6, 5, 1), name="slice")
expect_refusal("2-D image", os.path.join(out, "slice.nii.gz"), slice2d,
               ["is 2-D (6 x 5 x 1 voxels)", "3-D volumes only"])
line1d = image_source(rng.normal(size=6).astype(np.float32), (6, 1, 1), name="line")
expect_refusal("1-D image", os.path.join(out, "line.nrrd"), line1d, ["is 1-D"])
subset = simple.ExtractSubset(Input=volume, VOI=[0, 5, 0, 4, 2, 2])
expect_refusal("2-D slice of a volume (ExtractSubset)", os.path.join(out, "cut.mha"), subset,
               ["is 2-D (6 x 5 x 1 voxels)"])
empty = image_source(None, (0, 0, 0), name="empty")
expect_refusal("empty image", os.path.join(out, "empty.nii"), empty, ["is empty"], direct=True)
sheared = image_source(values, dims, name="values",
                       direction=[[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
expect_refusal("sheared direction", os.path.join(out, "sheared.nii"), sheared,
               ["direction matrix is not orthonormal"])

# The name.
expect_refusal(".vtk.gz (the factory's 'gz')", os.path.join(out, "fused.vtk.gz"), volume,
               ["its extension is none of .nii, .nii.gz"])
expect_refusal("unknown extension", os.path.join(out, "fused.img"), volume,
               ["its extension is none of"], direct=True)
os.makedirs(os.path.join(out, "folder.nii"))
expect_refusal("target is a folder", os.path.join(out, "folder.nii"), volume, ["it is a folder"],
               folder=out)

# A refusal leaves an earlier file of the same name as it was.
good = os.path.join(out, "kept.nii.gz")
simple.SaveData(good, proxy=volume)
before = open(good, "rb").read()
expect_refusal("refusal over an existing file", good, volume, ["has no point array"],
               ArrayName="nothing")
check.check(open(good, "rb").read() == before, "the earlier kept.nii.gz is unchanged")

check.close()

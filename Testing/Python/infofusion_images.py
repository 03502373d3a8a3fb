"""PNG pictures as numpy arrays, and the comparison of a rendering with a committed baseline.

A comparison counts the pixels whose largest channel difference exceeds a tolerance
(antialiasing and rounding move a few pixels by a few levels) and fails when more than
a small fraction of the picture moved, or when the mean difference is large. A real
change (another colour map, a moved camera, a lost model) moves far more than that.
"""
import os
import shutil

import numpy as np

BASELINE_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                            "Data", "Baselines")


def read_png(path):
    """(height, width, 3) uint8, row 0 at the top, as an image viewer shows it."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkIOImage import vtkPNGReader

    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    width, height, _ = image.GetDimensions()
    if width < 1 or height < 1:
        raise IOError(f"cannot read {path!r} as PNG")
    scalars = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars())
    pixels = scalars.reshape(height, width, -1)[::-1]  # VTK's row 0 is the bottom
    return np.ascontiguousarray(pixels[..., :3]).astype(np.uint8)


def write_png(pixels, path):
    """Writes (height, width, 3) uint8 pixels, row 0 at the top."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter

    pixels = np.ascontiguousarray(np.asarray(pixels, dtype=np.uint8)[::-1])
    height, width = pixels.shape[:2]
    image = vtkImageData()
    image.SetDimensions(width, height, 1)
    array = numpy_support.numpy_to_vtk(pixels.reshape(width * height, -1), deep=True)
    array.SetName("rgb")
    image.GetPointData().SetScalars(array)
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(image)
    writer.Write()
    return path


def difference(a, b):
    """Per pixel, the largest absolute channel difference (int array, height x width)."""
    a = np.asarray(a, dtype=np.int16)
    b = np.asarray(b, dtype=np.int16)
    if a.shape != b.shape:
        raise ValueError(f"pictures of different sizes: {a.shape} and {b.shape}")
    return np.abs(a - b).max(axis=-1)


class Comparison:
    """The figures of one comparison; ok when both stay under their limits."""

    def __init__(self, diff, tolerance, max_fraction, max_mean):
        self.tolerance = tolerance
        self.max_fraction = max_fraction
        self.max_mean = max_mean
        self.fraction = float(np.mean(diff > tolerance))
        self.mean = float(diff.mean())
        self.largest = int(diff.max())
        self.ok = self.fraction <= max_fraction and self.mean <= max_mean

    def __str__(self):
        return (f"{100 * self.fraction:.3f}% of pixels differ by more than {self.tolerance} "
                f"(limit {100 * self.max_fraction:.2f}%), mean difference {self.mean:.3f} "
                f"(limit {self.max_mean}), largest {self.largest}")


def compare(a, b, tolerance=24, max_fraction=0.005, max_mean=1.0):
    return Comparison(difference(a, b), tolerance, max_fraction, max_mean)


def compare_with_baseline(image_path, baseline_name, output_dir, **limits):
    """Compares a saved picture with Testing/Data/Baselines/<baseline_name>; prints the
    figures. On failure writes <name>.png (the picture) and <name>.diff.png (differences
    x4, red where beyond the tolerance) into output_dir. INFOFUSION_REBASELINE=1 copies the
    picture over the baseline instead (look at it before committing it)."""
    baseline_path = os.path.join(BASELINE_DIR, baseline_name)
    if os.environ.get("INFOFUSION_REBASELINE") == "1":
        shutil.copyfile(image_path, baseline_path)
        print(f"baseline {baseline_path} rewritten from {image_path}")
    if not os.path.exists(baseline_path):
        print(f"no baseline {baseline_path}")
        return None
    image = read_png(image_path)
    baseline = read_png(baseline_path)
    if image.shape != baseline.shape:
        print(f"{baseline_name}: picture {image.shape} and baseline {baseline.shape} differ in size")
        return None
    result = compare(image, baseline, **limits)
    print(f"{baseline_name}: {result}")
    if not result.ok:
        stem = os.path.splitext(baseline_name)[0]
        shutil.copyfile(image_path, os.path.join(output_dir, stem + ".png"))
        diff = difference(image, baseline)
        picture = np.repeat(np.clip(diff * 4, 0, 255).astype(np.uint8)[..., None], 3, axis=-1)
        picture[diff > result.tolerance] = (255, 0, 0)
        write_png(picture, os.path.join(output_dir, stem + ".diff.png"))
        print(f"wrote {stem}.png and {stem}.diff.png into {output_dir}")
    return result

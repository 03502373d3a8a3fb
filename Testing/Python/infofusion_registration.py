"""Shared parts of the registration tests: volumes as numpy with their physical geometry,
known transforms, a moving image resampled through one (numpy trilinear, written here so
the ground truth does not depend on the code under test), and the target registration
error. Not a test by itself."""
import math
import os
import time

import numpy as np

from infofusion_testing import (Checker, fetch_image, image_source, load_plugin, parse_args,
                                point_array, require_data)


class Volume:
    """A scalar volume as numpy (z, y, x) with spacing, origin and direction (row-major),
    point = origin + direction @ (index * spacing), index = (i, j, k) = (x, y, z)."""

    def __init__(self, values, spacing, origin, direction, name="values"):
        self.values = np.asarray(values)
        self.spacing = np.asarray(spacing, dtype=float)
        self.origin = np.asarray(origin, dtype=float)
        self.direction = np.asarray(direction, dtype=float).reshape(3, 3)
        self.name = name

    @property
    def dims(self):
        """(nx, ny, nz)"""
        return tuple(int(n) for n in self.values.shape[::-1])

    def points(self, mask=None):
        """Physical points of the voxels (N x 3), in VTK point order, optionally masked."""
        nz, ny, nx = self.values.shape
        k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
        index = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1).astype(float)
        if mask is not None:
            index = index[np.asarray(mask).ravel()]
        return self.origin + (index * self.spacing) @ self.direction.T

    def corners(self):
        nx, ny, nz = self.dims
        index = np.array([[i, j, k] for i in (0, nx - 1) for j in (0, ny - 1) for k in (0, nz - 1)],
                         dtype=float)
        return self.origin + (index * self.spacing) @ self.direction.T

    def centre(self):
        return self.corners().mean(axis=0)

    def sample(self, points, outside=0.0):
        """Trilinear interpolation at physical points (N x 3); `outside` beyond the grid."""
        index = np.linalg.solve(self.direction, (points - self.origin).T).T / self.spacing
        nx, ny, nz = self.dims
        values = self.values.astype(np.float64)
        result = np.full(len(points), float(outside))
        inside = ((index[:, 0] >= 0) & (index[:, 0] <= nx - 1) & (index[:, 1] >= 0)
                  & (index[:, 1] <= ny - 1) & (index[:, 2] >= 0) & (index[:, 2] <= nz - 1))
        x = index[inside]
        base = np.minimum(np.floor(x).astype(np.int64), np.array([nx - 2, ny - 2, nz - 2]))
        base = np.maximum(base, 0)
        f = x - base
        acc = np.zeros(len(x))
        for dz in (0, 1):
            wz = f[:, 2] if dz else 1.0 - f[:, 2]
            for dy in (0, 1):
                wy = f[:, 1] if dy else 1.0 - f[:, 1]
                for dx in (0, 1):
                    wx = f[:, 0] if dx else 1.0 - f[:, 0]
                    acc += wx * wy * wz * values[base[:, 2] + dz, base[:, 1] + dy, base[:, 0] + dx]
        result[inside] = acc
        return result

    def source(self):
        """A pipeline source of this volume (with its direction)."""
        return image_source(np.ascontiguousarray(self.values), self.dims, spacing=tuple(self.spacing),
                            origin=tuple(self.origin), name=self.name, direction=self.direction)


def read_volume(simple, path):
    reader = simple.OpenDataFile(path)
    image = fetch_image(reader)
    name = image.GetPointData().GetScalars().GetName()
    nx, ny, nz = image.GetDimensions()
    values = point_array(image, name).reshape(nz, ny, nx)
    m = image.GetDirectionMatrix()
    direction = [[m.GetElement(r, c) for c in range(3)] for r in range(3)]
    extent = image.GetExtent()
    assert extent[0] == extent[2] == extent[4] == 0
    return reader, Volume(values, image.GetSpacing(), image.GetOrigin(), direction, name)


def start_pair_test(namespace, fixed_name, moving_name):
    """The set-up of a registration test on two volumes of ../shared/data: the arguments,
    the skip (SKIP_RETURN_CODE) unless --data holds both, the plugin loaded into `namespace`
    (the test's globals()), a Checker, and both volumes read. Returns (args, simple, check,
    (fixed reader, fixed Volume), (moving reader, moving Volume))."""
    args = parse_args()
    require_data(args, fixed_name, moving_name)
    simple = load_plugin(args, namespace)
    return (args, simple, Checker(), read_volume(simple, os.path.join(args.data, fixed_name)),
            read_volume(simple, os.path.join(args.data, moving_name)))


def rotation(degrees_x, degrees_y, degrees_z):
    ax, ay, az = (math.radians(a) for a in (degrees_x, degrees_y, degrees_z))
    rx = np.array([[1, 0, 0], [0, math.cos(ax), -math.sin(ax)], [0, math.sin(ax), math.cos(ax)]])
    ry = np.array([[math.cos(ay), 0, math.sin(ay)], [0, 1, 0], [-math.sin(ay), 0, math.cos(ay)]])
    rz = np.array([[math.cos(az), -math.sin(az), 0], [math.sin(az), math.cos(az), 0], [0, 0, 1]])
    return rz @ ry @ rx


def transform_about(linear, translation, centre):
    """4x4 mapping x -> linear (x - centre) + centre + translation (fixed -> moving)."""
    t = np.eye(4)
    t[:3, :3] = linear
    t[:3, 3] = centre + np.asarray(translation, dtype=float) - linear @ centre
    return t


def apply(t, points):
    return points @ t[:3, :3].T + t[:3, 3]


def moving_image(source, true_transform, spacing, direction=np.eye(3), margin=10.0, name=None):
    """The moving image M with M(T(x)) = source(x) for T = true_transform (fixed -> moving),
    on a grid of its own covering the transformed source, with the given spacing and
    direction: M(y) = source(T^-1 y), trilinear."""
    direction = np.asarray(direction, dtype=float)
    corners = apply(true_transform, source.corners())
    local = corners @ direction  # coordinates along the moving grid's axes
    low = local.min(axis=0) - margin
    high = local.max(axis=0) + margin
    spacing = np.asarray(spacing, dtype=float)
    dims = np.ceil((high - low) / spacing).astype(int) + 1
    origin = direction @ low
    grid = Volume(np.zeros(dims[::-1], dtype=np.float32), spacing, origin, direction,
                  name or source.name + "_moving")
    inverse = np.linalg.inv(true_transform)
    values = source.sample(apply(inverse, grid.points()), outside=float(source.values.min()))
    grid.values = values.reshape(dims[::-1]).astype(np.float32)
    return grid


def pet_moved(t1, pet):
    """The PET tests' known motion (test_registration_pet, test_registration_reproducible):
    a rigid transform about the T1's centre, and the PET moved through it onto a grid of
    2.2 x 2.0 x 2.4 mm. Returns (transform, moving Volume)."""
    truth = transform_about(rotation(5.0, -4.0, 6.0), (6.0, -7.0, 5.0), t1.centre())
    return truth, moving_image(pet, truth, spacing=(2.2, 2.0, 2.4))


def transform_of(image):
    array = image.GetFieldData().GetArray("Transform")
    assert array is not None and array.GetNumberOfComponents() == 16, "no 16-value Transform"
    return np.array(array.GetTuple(0)).reshape(4, 4)


def target_registration_error(estimated, true_transform, points):
    """Per-point distance |T_est(x) - T_true(x)| in mm."""
    return np.linalg.norm(apply(estimated, points) - apply(true_transform, points), axis=1)


def register(make, fixed, moving, **properties):
    """Runs make = MultimodalRegistration (from the test's globals, where LoadPlugin put it);
    returns (proxy, output image, transform, seconds)."""
    registration = make(FixedImage=fixed, MovingImage=moving)
    for key, value in properties.items():
        setattr(registration, key, value)
    start = time.perf_counter()
    registration.UpdatePipeline()
    seconds = time.perf_counter() - start
    image = fetch_image(registration)
    return registration, image, transform_of(image), seconds


def report_run(check, label, errors, run, fixed):
    """Prints a registration run (label: its errors, as text; its time, metric value and
    iterations per level; its transform) and checks that its output lies on the fixed
    image's grid. run = register()'s (proxy, output, transform, seconds)."""
    _, output, estimated, seconds = run
    field = output.GetFieldData()
    print(f"{label}: {errors}; {seconds:.1f} s; metric {field.GetArray('MetricValue').GetTuple1(0):.5f}; "
          f"iterations per level {field.GetAbstractArray('IterationsPerLevel').GetValue(0)}")
    print(f"{label}: transform {matrix_text(estimated)}")
    check.check(tuple(output.GetDimensions()) == fixed.dims, f"{label}: output is not on the fixed grid")


def matrix_text(t):
    """The matrix as printed for the reproducibility comparison (17 significant digits)."""
    return " ".join(f"{v:.17g}" for v in np.asarray(t).ravel())

"""Helpers for the sub-extent tests (issue 6): arrays of an image, crops of the whole
output, bit-exact comparison, the extents vtkExtentTranslator gives a piece."""
import hashlib

import numpy as np


def point_arrays(image):
    """{name: numpy array} of every point array (a copy, safe across re-executions)."""
    from vtkmodules.util import numpy_support

    pd = image.GetPointData()
    out = {}
    for i in range(pd.GetNumberOfArrays()):
        array = pd.GetArray(i)
        out[array.GetName()] = np.array(numpy_support.vtk_to_numpy(array), copy=True)
    return out


def crop(values, whole_extent, extent):
    """The voxels of `extent` out of a flat array over `whole_extent` (x fastest)."""
    e, w = extent, whole_extent
    if e[1] < e[0] or e[3] < e[2] or e[5] < e[4]:
        return values[:0]
    dims = [w[1] - w[0] + 1, w[3] - w[2] + 1, w[5] - w[4] + 1]
    comps = values.shape[1:] if values.ndim > 1 else ()
    grid = values.reshape([dims[2], dims[1], dims[0]] + list(comps))
    box = grid[e[4] - w[4]:e[5] - w[4] + 1, e[2] - w[2]:e[3] - w[2] + 1, e[0] - w[0]:e[1] - w[0] + 1]
    return np.ascontiguousarray(box).reshape([-1] + list(comps))


def same_bits(a, b):
    """Equal dtype, shape and bytes (NaNs included, -0 distinct from 0)."""
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def digest(values):
    return hashlib.sha256(np.ascontiguousarray(values).tobytes()).hexdigest()


def compare_to_crop(check, label, image, whole_arrays, whole_extent, extent):
    """`image` has exactly `extent` and every whole array, cropped, bit for bit."""
    got_extent = list(image.GetExtent())
    empty = extent[1] < extent[0] or extent[3] < extent[2] or extent[5] < extent[4]
    if empty:
        check.check(image.GetNumberOfPoints() == 0,
                    f"{label}: empty request gives no voxels, not {image.GetNumberOfPoints()}")
        return
    check.check(got_extent == list(extent), f"{label}: extent {got_extent}, asked {list(extent)}")
    arrays = point_arrays(image)
    check.check(sorted(arrays) == sorted(whole_arrays),
                f"{label}: arrays {sorted(arrays)}, whole output has {sorted(whole_arrays)}")
    for name, values in whole_arrays.items():
        if name not in arrays:
            continue
        expected = crop(values, whole_extent, extent)
        check.check(same_bits(arrays[name], expected),
                    f"{label}: '{name}' differs from the crop of the whole output "
                    f"({arrays[name].dtype}{arrays[name].shape} vs {expected.dtype}{expected.shape}, "
                    f"max |diff| "
                    f"{np.max(np.abs(arrays[name].astype(float) - expected.astype(float))) if arrays[name].shape == expected.shape and expected.size else 'n/a'})")


def test_extents(whole_extent, rng, count):
    """A deterministic list of sub-extents: the whole one, single voxels, slabs along each
    axis, corners and `count` random boxes."""
    w = list(whole_extent)
    out = [w, [w[0], w[0], w[2], w[2], w[4], w[4]], [w[1], w[1], w[3], w[3], w[5], w[5]]]
    for axis in range(3):
        lo, hi = w[2 * axis], w[2 * axis + 1]
        mid = (lo + hi) // 2
        for a, b in ((lo, mid), (mid + 1, hi), (mid, mid)):
            e = list(w)
            e[2 * axis], e[2 * axis + 1] = a, b
            out.append(e)
    for _ in range(count):
        e = []
        for axis in range(3):
            lo, hi = w[2 * axis], w[2 * axis + 1]
            a, b = sorted(int(v) for v in rng.integers(lo, hi + 1, size=2))
            e += [a, b]
        out.append(e)
    return out


def piece_extent(piece, pieces, whole_extent, ghost=0):
    """The extent VTK 9.2's vtkStreamingDemandDrivenPipeline gives a source that sets
    CAN_PRODUCE_SUB_EXTENT for piece `piece` of `pieces` (BLOCK_MODE split)."""
    from vtkmodules.vtkCommonExecutionModel import vtkExtentTranslator

    out = [0] * 6
    translator = vtkExtentTranslator()
    translator.PieceToExtentThreadSafe(piece, pieces, ghost, list(whole_extent), out,
                                       vtkExtentTranslator.BLOCK_MODE, 0)
    return out


def request(alg, port, extent, piece=0, pieces=1, ghost=0, unrestricted=False):
    """Updates output `port` of `alg` for `extent` as piece `piece` of `pieces`. The
    port's data is released first, so that the source runs even when its current output
    holds the extent (the pipeline would otherwise keep the larger one; EXACT_EXTENT does
    not force it). The port's output data object."""
    from vtkmodules.vtkCommonCore import vtkInformation, vtkInformationVector
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp

    requests = vtkInformationVector()
    for p in range(alg.GetNumberOfOutputPorts()):
        info = vtkInformation()
        if p == port:
            info.Set(sddp.UPDATE_PIECE_NUMBER(), piece)
            info.Set(sddp.UPDATE_NUMBER_OF_PIECES(), pieces)
            info.Set(sddp.UPDATE_NUMBER_OF_GHOST_LEVELS(), ghost)
            info.Set(sddp.UPDATE_EXTENT(), list(extent), 6)
            if unrestricted:  # lets an extent beyond the whole one reach the algorithm
                info.Set(sddp.UNRESTRICTED_UPDATE_EXTENT(), 1)
        requests.Append(info)
    alg.GetOutputDataObject(port).ReleaseData()
    alg.Update(port, requests)
    return alg.GetOutputDataObject(port)

// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file TrilinearResampler.h
/// SPEC section 1: B is resampled onto A's grid with trilinear interpolation when the
/// grids differ. A voxel of A whose physical point falls outside B does not overlap.
#include "GridGeometry.h"

#include <cstdint>
#include <vector>

namespace infofusion
{

struct ResampleResult
{
  std::vector<float> values;   // on the target grid; NaN where not overlapping
  std::vector<uint8_t> overlap; // 1 where the target point lies inside the source grid
  int64_t overlapCount = 0;
};

/// Throws std::invalid_argument for empty grids or a singular direction matrix.
/// A non-finite source sample taking part in an interpolation gives NaN.
/// Each target voxel's point origin + direction * (index .* spacing) is taken into the
/// source's continuous index; it overlaps when every index lies in [0, dim-1] to within
/// 1e-6 voxels (a dimension of size 1 needs an index of ~0). Only neighbours with a
/// non-zero weight take part (the upper one is clamped away at the last index), and a
/// continuous index within 1e-9 of an integer is snapped to it, so identical grids
/// reproduce the source exactly. Zero or non-finite spacing/origin also throws.
/// Bit-identical for any thread count; reuses out's storage.
template <typename T>
void resampleTrilinear(const T* source, const GridGeometry& sourceGrid,
  const GridGeometry& targetGrid, ResampleResult& out);

} // namespace infofusion

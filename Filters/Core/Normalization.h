// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Normalization.h
/// SPEC section 5: M^ = (M - min) / (max - min) over the valid (finite) voxels, then
/// collapse by voxel quantiles: values at or below the CollapseMin quantile become 0,
/// at or above the (100 - CollapseMax) quantile become 1; the rest are replaced, not
/// renormalized (thesis 4.2.2). The max collapse is applied last, so it wins where the
/// two overlap.
#include <cstdint>

namespace infofusion
{

struct NormalizationSummary
{
  double minimum = 0.0; // over finite voxels of M
  double maximum = 0.0;
  double lowCut = 0.0;  // M at the CollapseMin quantile (if any collapse)
  double highCut = 0.0; // M at the (100 - CollapseMax) quantile (if any collapse)
  int64_t finiteCount = 0;
};

/// `out` may alias `map`. NaN stays NaN. Percentages outside [0, 100] throw
/// std::invalid_argument. The quantile of q percent over n finite voxels is the
/// k-th smallest value with k = ceil(q/100 * n) (k = 0: no collapse).
NormalizationSummary normalizeAndCollapse(const float* map, int64_t count,
  double collapseMinPercent, double collapseMaxPercent, float* out);

} // namespace infofusion

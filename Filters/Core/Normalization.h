// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Normalization.h
/// SPEC section 5: M^ = (M - min) / (max - min) over the valid (finite) voxels, then
/// collapse by voxel quantiles: values at or below the CollapseMin quantile become 0,
/// at or above the (100 - CollapseMax) quantile become 1; the rest are replaced, not
/// renormalized (thesis 4.2.2). The max collapse is applied last, so it wins where the
/// two overlap.
#include <cstdint>
#include <vector>

namespace infofusion
{

struct NormalizationSummary
{
  double minimum = 0.0; // over finite voxels of M
  double maximum = 0.0;
  double lowCut = 0.0;  // M at the CollapseMin quantile (if any collapse)
  double highCut = 0.0; // M at the (100 - CollapseMax) quantile (if any collapse)
  int64_t finiteCount = 0;
  bool lowCollapse = false;  // lowCut applies (a CollapseMin > 0 picked k >= 1)
  bool highCollapse = false; // highCut applies
};

class Reduction;

/// What every normalization of one map needs, whatever its collapse: the range and count of
/// its finite values and, once a collapse has asked for it, the histogram of the top 16 bits
/// of their order-preserving keys (the first level of the radix selection). Kept by the
/// caller while the map is unchanged, it makes a change of CollapseMin/Max cost one scan
/// for the cuts' buckets instead of two full passes, and a change back to no collapse
/// cost nothing but the final pass. Under a distributed reduction it holds the global
/// figures, so every process must keep or clear it at the same time.
struct MapStatistics
{
  bool valid = false; // false: summarizeMap computes (and keeps) the figures below
  double minimum = 0.0;
  double maximum = 0.0;
  int64_t finiteCount = 0;
  std::vector<uint64_t> keyHistogram; // 65536 buckets, or empty until a collapse needs it
  /// Call when the map changes.
  void clear();
};

/// `out` may alias `map`. NaN stays NaN (and +-inf, not being finite, becomes NaN).
/// Percentages outside [0, 100] (or NaN) throw std::invalid_argument. The quantile of
/// q percent over n finite voxels is the k-th smallest value with k = ceil(q/100 * n)
/// (q*n/100 within 1e-12 relative of an integer counts as that integer, so 10% of 1000
/// is k = 100). A percentage of 0 means no collapse on that side (so 0/0 leaves M^
/// untouched, even for a constant map); CollapseMin > 0 gives k >= 1. CollapseMax = 100
/// gives q = 0, whose k is taken as 1 (the smallest value): every voxel becomes 1.
/// No finite voxel: every output is NaN and the summary is all zeros. Bit-identical
/// for any thread count (the cuts come from an exact two-pass radix selection).
/// With a distributed `reduction` (collective), the range and the cuts are those of every
/// process's `map` together, computed exactly (integer histograms), so each process's part
/// is bit for bit the serial result on that part; `count` may then be 0.
NormalizationSummary normalizeAndCollapse(const float* map, int64_t count,
  double collapseMinPercent, double collapseMaxPercent, float* out,
  Reduction* reduction = nullptr);

/// The two halves of normalizeAndCollapse: the statistics of `map` (collective when
/// `reduction` is distributed), and their application to a map, which may be another
/// one: a distributed run takes the statistics over the voxels a process owns and applies
/// them to its ghost voxels too. With `statistics`, the map's figures are taken from it
/// when valid and stored in it otherwise; the summary is the same either way.
NormalizationSummary summarizeMap(const float* map, int64_t count, double collapseMinPercent,
  double collapseMaxPercent, Reduction* reduction = nullptr,
  MapStatistics* statistics = nullptr);
void applyNormalization(
  const float* map, int64_t count, const NormalizationSummary& summary, float* out);

/// The range applyNormalization's output takes when `summary` is the map's own (not a
/// distributed one's: a piece need not hold the global extremes): lo = the value it gives
/// the minimum, hi = the value it gives the maximum, since the mapping does not decrease
/// with M and every other voxel is NaN. False (range untouched) when the map has no finite
/// value. Spares the output's range a pass over it (ParaView's data information).
bool normalizedRange(const NormalizationSummary& summary, double range[2]);

} // namespace infofusion

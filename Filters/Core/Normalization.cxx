// SPDX-License-Identifier: BSD-3-Clause
#include "Normalization.h"

#include "ParallelFor.h"
#include "Reduction.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace infofusion
{
namespace
{

constexpr int64_t kChunk = 1 << 16;
constexpr int kRadix = 1 << 16;

/// Order-preserving map of (non-NaN) floats onto uint32.
inline uint32_t orderedKey(float f)
{
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return (u >> 31) ? ~u : (u | 0x80000000u);
}

inline float fromOrderedKey(uint32_t k)
{
  const uint32_t u = (k >> 31) ? (k & 0x7FFFFFFFu) : ~k;
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

void checkPercent(double percent, const char* name)
{
  if (!(percent >= 0.0 && percent <= 100.0))
  {
    throw std::invalid_argument(std::string("InfoFusion: ") + name +
      " must be a percentage from 0 to 100, got " + std::to_string(percent) + ".");
  }
}

/// k = ceil(q/100 * n), computed as q*n/100 and snapped to the nearest integer when
/// floating error alone separates them (10% of 1000 is 100, not 101).
int64_t quantileRank(double q, int64_t n)
{
  const double x = q * static_cast<double>(n) / 100.0;
  const double r = std::nearbyint(x);
  double k = std::fabs(x - r) <= 1e-12 * std::max(1.0, std::fabs(x)) ? r : std::ceil(x);
  k = std::min(std::max(k, 0.0), static_cast<double>(n));
  return static_cast<int64_t>(k);
}

/// Finds the bucket holding the 0-based rank `rank` of a histogram; `rank` becomes the
/// rank inside that bucket.
int findBucket(const std::vector<uint64_t>& histogram, uint64_t& rank)
{
  uint64_t below = 0;
  for (int b = 0; b < kRadix; ++b)
  {
    if (below + histogram[b] > rank)
    {
      rank -= below;
      return b;
    }
    below += histogram[b];
  }
  return kRadix - 1; // unreachable for rank < total
}

struct Pass1
{
  float minimum = std::numeric_limits<float>::infinity();
  float maximum = -std::numeric_limits<float>::infinity();
  int64_t finite = 0;
};

} // namespace

NormalizationSummary summarizeMap(const float* map,
  int64_t count,
  double collapseMinPercent,
  double collapseMaxPercent,
  Reduction* reduction)
{
  checkPercent(collapseMinPercent, "CollapseMin");
  checkPercent(collapseMaxPercent, "CollapseMax");
  NormalizationSummary summary;
  const bool distributed = isDistributed(reduction);
  if (count < 0 || (count <= 0 && !distributed))
  {
    return summary;
  }
  if (count > 0 && !map)
  {
    throw std::invalid_argument("InfoFusion: normalizeAndCollapse needs input and output maps.");
  }
  const bool wantLow = collapseMinPercent > 0.0;
  const bool wantHigh = collapseMaxPercent > 0.0;
  const bool wantCollapse = wantLow || wantHigh;

  // Pass 1: range, finite count and (for a collapse) the histogram of the top 16 key bits.
  const int chunks = parallelChunkCount(count, kChunk);
  std::vector<Pass1> partial(chunks);
  std::vector<std::vector<uint32_t>> high(wantCollapse ? chunks : 0);
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int c)
    {
      Pass1 p;
      uint32_t* h = nullptr;
      if (wantCollapse)
      {
        high[c].assign(kRadix, 0);
        h = high[c].data();
      }
      if (!h)
      {
        // No collapse: branch-free in independent lanes, so that it vectorizes
        // (|v| <= max is false for NaN and +-inf; min and max do not depend on order).
        constexpr int kLanes = 16;
        const float inf = std::numeric_limits<float>::infinity();
        const float top = std::numeric_limits<float>::max();
        float lmn[kLanes], lmx[kLanes];
        int32_t lfinite[kLanes];
        for (int l = 0; l < kLanes; ++l)
        {
          lmn[l] = inf;
          lmx[l] = -inf;
          lfinite[l] = 0;
        }
        int64_t i = begin;
        for (; i + kLanes <= end; i += kLanes)
        {
          for (int l = 0; l < kLanes; ++l)
          {
            const float v = map[i + l];
            const bool ok = std::fabs(v) <= top;
            const float forMin = ok ? v : inf;
            const float forMax = ok ? v : -inf;
            lmn[l] = forMin < lmn[l] ? forMin : lmn[l];
            lmx[l] = forMax > lmx[l] ? forMax : lmx[l];
            lfinite[l] += ok ? 1 : 0;
          }
        }
        for (; i < end; ++i)
        {
          const float v = map[i];
          if (std::fabs(v) <= top)
          {
            lmn[0] = v < lmn[0] ? v : lmn[0];
            lmx[0] = v > lmx[0] ? v : lmx[0];
            ++lfinite[0];
          }
        }
        for (int l = 0; l < kLanes; ++l)
        {
          p.minimum = lmn[l] < p.minimum ? lmn[l] : p.minimum;
          p.maximum = lmx[l] > p.maximum ? lmx[l] : p.maximum;
          p.finite += lfinite[l];
        }
      }
      else
      {
        for (int64_t i = begin; i < end; ++i)
        {
          const float v = map[i];
          if (!std::isfinite(v))
          {
            continue;
          }
          p.minimum = v < p.minimum ? v : p.minimum;
          p.maximum = v > p.maximum ? v : p.maximum;
          ++p.finite;
          ++h[orderedKey(v) >> 16];
        }
      }
      partial[c] = p;
    },
    kChunk);
  Pass1 all;
  for (const Pass1& p : partial)
  {
    all.minimum = std::min(all.minimum, p.minimum);
    all.maximum = std::max(all.maximum, p.maximum);
    all.finite += p.finite;
  }
  std::vector<uint64_t> merged(wantCollapse ? kRadix : 0, 0);
  for (const auto& h : high)
  {
    for (size_t b = 0; b < h.size(); ++b)
    {
      merged[b] += h[b];
    }
  }
  high.clear();
  if (distributed)
  {
    double lo = all.minimum, hi = all.maximum;
    uint64_t finite = static_cast<uint64_t>(all.finite);
    reduction->minimum(&lo, 1);
    reduction->maximum(&hi, 1);
    reduction->sum(&finite, 1);
    if (wantCollapse)
    {
      reduction->sum(merged.data(), kRadix);
    }
    all.minimum = static_cast<float>(lo);
    all.maximum = static_cast<float>(hi);
    all.finite = static_cast<int64_t>(finite);
  }
  summary.finiteCount = all.finite;
  if (all.finite == 0)
  {
    return summary;
  }
  summary.minimum = all.minimum;
  summary.maximum = all.maximum;

  // The cuts: exact k-th smallest values by a two-level radix selection.
  const int64_t n = all.finite;
  const int64_t kLow = wantLow ? quantileRank(collapseMinPercent, n) : 0;
  // CollapseMax = 100 asks for every voxel: the 0 quantile is taken as the smallest value.
  const int64_t kHigh =
    wantHigh ? std::max<int64_t>(1, quantileRank(100.0 - collapseMaxPercent, n)) : 0;
  const bool doLow = kLow > 0;
  const bool doHigh = kHigh > 0;
  float lowCut = 0.0f, highCut = 0.0f;
  if (doLow || doHigh)
  {
    uint64_t rankLow = doLow ? static_cast<uint64_t>(kLow - 1) : 0;
    uint64_t rankHigh = doHigh ? static_cast<uint64_t>(kHigh - 1) : 0;
    const int bucketLow = doLow ? findBucket(merged, rankLow) : -1;
    const int bucketHigh = doHigh ? findBucket(merged, rankHigh) : -1;
    // Pass 2: low 16 bits of the values in the (at most two) buckets.
    std::vector<std::vector<uint32_t>> lowHist(chunks), highHist(chunks);
    parallelFor(
      0,
      count,
      [&](int64_t begin, int64_t end, int c)
      {
        lowHist[c].assign(doLow ? kRadix : 0, 0);
        highHist[c].assign(doHigh ? kRadix : 0, 0);
        for (int64_t i = begin; i < end; ++i)
        {
          const float v = map[i];
          if (!std::isfinite(v))
          {
            continue;
          }
          const uint32_t key = orderedKey(v);
          const int bucket = static_cast<int>(key >> 16);
          if (bucket == bucketLow)
          {
            ++lowHist[c][key & 0xFFFFu];
          }
          if (bucket == bucketHigh)
          {
            ++highHist[c][key & 0xFFFFu];
          }
        }
      },
      kChunk);
    auto exactValue = [&](std::vector<std::vector<uint32_t>>& hists, int bucket, uint64_t rank)
    {
      std::vector<uint64_t> sum(kRadix, 0);
      for (const auto& h : hists)
      {
        // (A chunk never run, as for a process owning no voxel, has no histogram.)
        for (size_t b = 0; b < h.size(); ++b)
        {
          sum[b] += h[b];
        }
      }
      if (distributed)
      {
        reduction->sum(sum.data(), kRadix);
      }
      const int lowBits = findBucket(sum, rank);
      return fromOrderedKey((static_cast<uint32_t>(bucket) << 16) | static_cast<uint32_t>(lowBits));
    };
    if (doLow)
    {
      lowCut = exactValue(lowHist, bucketLow, rankLow);
      summary.lowCut = lowCut;
    }
    if (doHigh)
    {
      highCut = exactValue(highHist, bucketHigh, rankHigh);
      summary.highCut = highCut;
    }
  }

  summary.lowCollapse = doLow;
  summary.highCollapse = doHigh;
  return summary;
}

void applyNormalization(
  const float* map, int64_t count, const NormalizationSummary& summary, float* out)
{
  if (count <= 0)
  {
    return;
  }
  if (!map || !out)
  {
    throw std::invalid_argument("InfoFusion: normalizeAndCollapse needs input and output maps.");
  }
  if (summary.finiteCount == 0)
  {
    parallelFor(0,
      count,
      [&](int64_t begin, int64_t end, int)
      {
        for (int64_t i = begin; i < end; ++i)
        {
          out[i] = std::numeric_limits<float>::quiet_NaN();
        }
      });
    return;
  }
  const bool doLow = summary.lowCollapse;
  const bool doHigh = summary.highCollapse;
  const float lowCut = static_cast<float>(summary.lowCut);
  const float highCut = static_cast<float>(summary.highCut);
  // Pass 3: M^ = (M - min) / (max - min), 0 where max = min; then the collapse (max last).
  const double minimum = summary.minimum;
  const double range = summary.maximum - minimum;
  const double inverse = range > 0.0 ? 1.0 / range : 0.0;
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int)
    {
      // Branch-free, so that it vectorizes; the same arithmetic for every voxel.
      const float nan = std::numeric_limits<float>::quiet_NaN();
      const float top = std::numeric_limits<float>::max();
      const float low = doLow ? lowCut : -std::numeric_limits<float>::infinity();
      const float high = doHigh ? highCut : std::numeric_limits<float>::infinity();
      for (int64_t i = begin; i < end; ++i)
      {
        const float v = map[i];
        float m = static_cast<float>((static_cast<double>(v) - minimum) * inverse);
        m = m > 1.0f ? 1.0f : m;
        m = (doLow && v <= low) ? 0.0f : m;
        m = (doHigh && v >= high) ? 1.0f : m;
        out[i] = std::fabs(v) <= top ? m : nan;
      }
    },
    kChunk);
}

NormalizationSummary normalizeAndCollapse(const float* map,
  int64_t count,
  double collapseMinPercent,
  double collapseMaxPercent,
  float* out,
  Reduction* reduction)
{
  if (count > 0 && (!map || !out))
  {
    throw std::invalid_argument("InfoFusion: normalizeAndCollapse needs input and output maps.");
  }
  const NormalizationSummary summary =
    summarizeMap(map, count, collapseMinPercent, collapseMaxPercent, reduction);
  applyNormalization(map, count, summary, out);
  return summary;
}

} // namespace infofusion

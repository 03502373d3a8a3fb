// SPDX-License-Identifier: BSD-3-Clause
#include "Normalization.h"

#include "FiniteValues.h"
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

/// Order-preserving keys of `n` floats, branch-free so that it vectorizes.
inline void orderedKeys(const float* values, int n, uint32_t* keys)
{
  for (int i = 0; i < n; ++i)
  {
    uint32_t u;
    std::memcpy(&u, values + i, sizeof u);
    const uint32_t negative = static_cast<uint32_t>(static_cast<int32_t>(u) >> 31);
    keys[i] = u ^ (negative | 0x80000000u);
  }
}

// The top 16 key bits of every finite float lie in [kFirstFiniteBucket, kLastFiniteBucket]
// (-FLT_MAX and FLT_MAX); -inf, +inf and the NaNs fall outside, so a pass may count every
// key without a test and drop those buckets afterwards.
constexpr int kFirstFiniteBucket = 0x0080;
constexpr int kLastFiniteBucket = 0xFF7F;

constexpr int kKeyBlock = 256;
// Interleaved copies of the counting table: a map with few distinct values (a CE map has
// one per intensity bin) would otherwise wait on its own previous increment of one bucket.
constexpr int kCopies = 4;
// Each uint32 copy gets at most a quarter of a segment, far below 2^32.
constexpr int64_t kSegment = int64_t(1) << 32;

/// Range and finite count of the map (collective when distributed).
void rangeOfFinite(const float* map, int64_t count, MapStatistics& statistics, Reduction* reduction)
{
  const int chunks = parallelChunkCount(count, kChunk);
  std::vector<FiniteLaneRange<float>> partial(chunks);
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int c) { partial[c] = finiteLaneRange<true>(map, begin, end); },
    kChunk);
  FiniteLaneRange<float> all;
  for (const FiniteLaneRange<float>& r : partial)
  {
    all.minimum = std::min(all.minimum, r.minimum);
    all.maximum = std::max(all.maximum, r.maximum);
    all.finite += r.finite;
  }
  double lo = all.minimum, hi = all.maximum;
  uint64_t finite = static_cast<uint64_t>(all.finite);
  if (isDistributed(reduction))
  {
    reduction->minimum(&lo, 1);
    reduction->maximum(&hi, 1);
    reduction->sum(&finite, 1);
  }
  statistics.finiteCount = static_cast<int64_t>(finite);
  statistics.minimum = statistics.finiteCount > 0 ? lo : 0.0;
  statistics.maximum = statistics.finiteCount > 0 ? hi : 0.0;
}

/// Counts the top 16 bits of m keys, spread over the kCopies interleaved tables h.
inline void countTopKeyBits(const uint32_t* keys, int m, uint32_t* const* h)
{
  int j = 0;
  for (; j + kCopies <= m; j += kCopies)
  {
    for (int k = 0; k < kCopies; ++k)
    {
      ++h[k][keys[j + k] >> 16];
    }
  }
  for (; j < m; ++j)
  {
    ++h[0][keys[j] >> 16];
  }
}

/// The top-key histogram of map[begin, end) into `part`. The uint32 tables are added into
/// it and cleared after every segment, before they could overflow.
void topKeyHistogramOfChunk(const float* map,
  int64_t begin,
  int64_t end,
  std::vector<uint64_t>& part)
{
  std::vector<uint32_t> copies(static_cast<size_t>(kCopies) * kRadix, 0);
  uint32_t* h[kCopies];
  for (int k = 0; k < kCopies; ++k)
  {
    h[k] = copies.data() + static_cast<size_t>(k) * kRadix;
  }
  part.assign(kRadix, 0);
  uint32_t keys[kKeyBlock];
  for (int64_t segment = begin; segment < end; segment += kSegment)
  {
    const int64_t segmentEnd = std::min(end, segment + kSegment);
    for (int64_t i = segment; i < segmentEnd; i += kKeyBlock)
    {
      const int m = static_cast<int>(std::min<int64_t>(kKeyBlock, segmentEnd - i));
      orderedKeys(map + i, m, keys);
      countTopKeyBits(keys, m, h);
    }
    for (int b = 0; b < kRadix; ++b)
    {
      for (int k = 0; k < kCopies; ++k)
      {
        part[b] += h[k][b];
        h[k][b] = 0;
      }
    }
  }
}

/// The histogram of the top 16 key bits of the finite values (collective when distributed).
std::vector<uint64_t> topKeyHistogram(const float* map, int64_t count, Reduction* reduction)
{
  const int chunks = parallelChunkCount(count, kChunk);
  std::vector<std::vector<uint64_t>> parts(chunks);
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int c) { topKeyHistogramOfChunk(map, begin, end, parts[c]); },
    kChunk);
  std::vector<uint64_t> merged(kRadix, 0);
  for (const auto& part : parts)
  {
    // (A chunk never run, as for a process owning no voxel, has no histogram.)
    for (size_t b = 0; b < part.size(); ++b)
    {
      merged[b] += part[b];
    }
  }
  std::fill(merged.begin(), merged.begin() + kFirstFiniteBucket, 0);
  std::fill(merged.begin() + kLastFiniteBucket + 1, merged.end(), 0);
  if (isDistributed(reduction))
  {
    reduction->sum(merged.data(), kRadix);
  }
  return merged;
}

/// Counts the low 16 bits of the m keys whose top bits are bucketLow (into lo) or
/// bucketHigh (into hi). Most runs of 32 voxels hold none of either bucket: a vectorized
/// test skips them.
inline void countBucketKeys(const uint32_t* keys,
  int m,
  uint32_t bucketLow,
  uint32_t bucketHigh,
  uint64_t* lo,
  uint64_t* hi)
{
  for (int first = 0; first < m; first += 32)
  {
    const int last = std::min(m, first + 32);
    uint32_t any = 0;
    for (int j = first; j < last; ++j)
    {
      const uint32_t top = keys[j] >> 16;
      any |= static_cast<uint32_t>(top == bucketLow) | static_cast<uint32_t>(top == bucketHigh);
    }
    if (!any)
    {
      continue;
    }
    for (int j = first; j < last; ++j)
    {
      const uint32_t top = keys[j] >> 16;
      if (top == bucketLow)
      {
        ++lo[keys[j] & 0xFFFFu];
      }
      if (top == bucketHigh)
      {
        ++hi[keys[j] & 0xFFFFu];
      }
    }
  }
}

/// The low 16 key bits of the finite values whose top bits are `bucketLow` or
/// `bucketHigh` (kRadix: none), one histogram for each (collective when distributed).
void bucketHistograms(const float* map, int64_t count, uint32_t bucketLow, uint32_t bucketHigh,
  std::vector<uint64_t>& low, std::vector<uint64_t>& high, Reduction* reduction)
{
  const bool doLow = bucketLow < static_cast<uint32_t>(kRadix);
  const bool doHigh = bucketHigh < static_cast<uint32_t>(kRadix);
  const int chunks = parallelChunkCount(count, kChunk);
  std::vector<std::vector<uint64_t>> lowParts(chunks), highParts(chunks);
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int c)
    {
      lowParts[c].assign(doLow ? kRadix : 0, 0);
      highParts[c].assign(doHigh ? kRadix : 0, 0);
      uint64_t* lo = lowParts[c].data();
      uint64_t* hi = highParts[c].data();
      uint32_t keys[kKeyBlock];
      for (int64_t i = begin; i < end; i += kKeyBlock)
      {
        const int m = static_cast<int>(std::min<int64_t>(kKeyBlock, end - i));
        orderedKeys(map + i, m, keys);
        countBucketKeys(keys, m, bucketLow, bucketHigh, lo, hi);
      }
    },
    kChunk);
  auto merge = [&](std::vector<std::vector<uint64_t>>& parts, std::vector<uint64_t>& sum)
  {
    sum.assign(kRadix, 0);
    for (const auto& part : parts)
    {
      for (size_t b = 0; b < part.size(); ++b)
      {
        sum[b] += part[b];
      }
    }
    if (isDistributed(reduction))
    {
      reduction->sum(sum.data(), kRadix);
    }
  };
  if (doLow)
  {
    merge(lowParts, low);
  }
  if (doHigh)
  {
    merge(highParts, high);
  }
}

} // namespace

void MapStatistics::clear()
{
  valid = false;
  minimum = maximum = 0.0;
  finiteCount = 0;
  keyHistogram.clear();
}

NormalizationSummary summarizeMap(const float* map,
  int64_t count,
  double collapseMinPercent,
  double collapseMaxPercent,
  Reduction* reduction,
  MapStatistics* statistics)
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
  MapStatistics local;
  MapStatistics& s = statistics ? *statistics : local;
  if (!s.valid)
  {
    s.clear();
    rangeOfFinite(map, count, s, reduction);
    s.valid = true;
  }
  summary.finiteCount = s.finiteCount;
  if (s.finiteCount == 0)
  {
    return summary;
  }
  summary.minimum = s.minimum;
  summary.maximum = s.maximum;

  // The cuts: exact k-th smallest values by a two-level radix selection.
  const int64_t n = s.finiteCount;
  const int64_t kLow = wantLow ? quantileRank(collapseMinPercent, n) : 0;
  // CollapseMax = 100 asks for every voxel: the 0 quantile is taken as the smallest value.
  const int64_t kHigh =
    wantHigh ? std::max<int64_t>(1, quantileRank(100.0 - collapseMaxPercent, n)) : 0;
  const bool doLow = kLow > 0;
  const bool doHigh = kHigh > 0;
  if (doLow || doHigh)
  {
    if (s.keyHistogram.empty())
    {
      s.keyHistogram = topKeyHistogram(map, count, reduction);
    }
    uint64_t rankLow = doLow ? static_cast<uint64_t>(kLow - 1) : 0;
    uint64_t rankHigh = doHigh ? static_cast<uint64_t>(kHigh - 1) : 0;
    const int bucketLow = doLow ? findBucket(s.keyHistogram, rankLow) : kRadix;
    const int bucketHigh = doHigh ? findBucket(s.keyHistogram, rankHigh) : kRadix;
    std::vector<uint64_t> low, high;
    bucketHistograms(map, count, static_cast<uint32_t>(bucketLow),
      static_cast<uint32_t>(bucketHigh), low, high, reduction);
    auto exactValue = [](const std::vector<uint64_t>& histogram, int bucket, uint64_t rank)
    {
      const int lowBits = findBucket(histogram, rank);
      return fromOrderedKey((static_cast<uint32_t>(bucket) << 16) | static_cast<uint32_t>(lowBits));
    };
    if (doLow)
    {
      summary.lowCut = exactValue(low, bucketLow, rankLow);
    }
    if (doHigh)
    {
      summary.highCut = exactValue(high, bucketHigh, rankHigh);
    }
  }
  summary.lowCollapse = doLow;
  summary.highCollapse = doHigh;
  return summary;
}

namespace
{
/// Pass 3's arithmetic for one voxel: M^ = (M - min) / (max - min), 0 where max = min; then
/// the collapse (max last); NaN where M is not finite. Branch-free, so that it vectorizes.
struct NormalizedValue
{
  explicit NormalizedValue(const NormalizationSummary& summary)
    : minimum(summary.minimum)
    , inverse(
        summary.maximum - summary.minimum > 0.0 ? 1.0 / (summary.maximum - summary.minimum) : 0.0)
    , doLow(summary.lowCollapse)
    , doHigh(summary.highCollapse)
    , low(doLow ? static_cast<float>(summary.lowCut) : -std::numeric_limits<float>::infinity())
    , high(doHigh ? static_cast<float>(summary.highCut) : std::numeric_limits<float>::infinity())
  {
  }
  float operator()(float v) const
  {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float top = std::numeric_limits<float>::max();
    float m = static_cast<float>((static_cast<double>(v) - minimum) * inverse);
    m = m > 1.0f ? 1.0f : m;
    m = (doLow && v <= low) ? 0.0f : m;
    m = (doHigh && v >= high) ? 1.0f : m;
    return std::fabs(v) <= top ? m : nan;
  }
  double minimum, inverse;
  bool doLow, doHigh;
  float low, high;
};
} // namespace

bool normalizedRange(const NormalizationSummary& summary, double range[2])
{
  if (summary.finiteCount <= 0)
  {
    return false;
  }
  const NormalizedValue normalized(summary);
  range[0] = normalized(static_cast<float>(summary.minimum));
  range[1] = normalized(static_cast<float>(summary.maximum));
  return true;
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
  // Pass 3, the same arithmetic for every voxel.
  parallelFor(
    0,
    count,
    [&](int64_t begin, int64_t end, int)
    {
      const NormalizedValue normalized(summary);
      for (int64_t i = begin; i < end; ++i)
      {
        out[i] = normalized(map[i]);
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

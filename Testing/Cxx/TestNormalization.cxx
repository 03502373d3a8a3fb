// SPDX-License-Identifier: BSD-3-Clause
// SPEC section 5: M^ = (M - min)/(max - min), then collapse by voxel quantiles.
#include "Normalization.h"
#include "ParallelFor.h"

#include "RandomSamples.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

using namespace infofusion;

namespace
{
const float kNaNf = std::numeric_limits<float>::quiet_NaN();
const float kInff = std::numeric_limits<float>::infinity();

std::vector<float> run(const std::vector<float>& m,
  double lowPercent,
  double highPercent,
  NormalizationSummary* summary = nullptr)
{
  std::vector<float> out(m.size(), -7.0f);
  const NormalizationSummary s = normalizeAndCollapse(
    m.data(), static_cast<int64_t>(m.size()), lowPercent, highPercent, out.data());
  if (summary)
  {
    *summary = s;
  }
  return out;
}

/// The summary normalizeAndCollapse gives for m at these collapse percentages.
NormalizationSummary summaryOf(const std::vector<float>& m, double lowPercent, double highPercent)
{
  NormalizationSummary s;
  run(m, lowPercent, highPercent, &s);
  return s;
}

/// 1, 2, ..., n.
std::vector<float> oneTo(int n)
{
  std::vector<float> v(static_cast<size_t>(n));
  std::iota(v.begin(), v.end(), 1.0f);
  return v;
}

void expectMap(const std::vector<float>& got, const std::vector<double>& expected)
{
  ASSERT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size(); ++i)
  {
    if (std::isnan(expected[i]))
    {
      EXPECT_TRUE(std::isnan(got[i])) << "voxel " << i << " got " << got[i];
    }
    else
    {
      EXPECT_FLOAT_EQ(got[i], static_cast<float>(expected[i])) << "voxel " << i;
    }
  }
}
} // namespace

TEST(Normalization, MinMaxWithoutCollapse)
{
  // min 2, max 10: (M - 2) / 8. NaN stays NaN.
  NormalizationSummary s;
  const std::vector<float> out = run({ 2, 4, 6, kNaNf, 10, 3 }, 0, 0, &s);
  expectMap(out, { 0.0, 2.0 / 8, 4.0 / 8, NAN, 1.0, 1.0 / 8 });
  EXPECT_EQ(s.minimum, 2.0);
  EXPECT_EQ(s.maximum, 10.0);
  EXPECT_EQ(s.finiteCount, 5);
}

TEST(Normalization, InfinityIsNotAValidVoxel)
{
  NormalizationSummary s;
  const std::vector<float> out = run({ kInff, 1, 3, -kInff, 2 }, 0, 0, &s);
  expectMap(out, { NAN, 0.0, 1.0, NAN, 0.5 });
  EXPECT_EQ(s.finiteCount, 3);
  EXPECT_EQ(s.maximum, 3.0);
}

TEST(Normalization, ConstantMapIsZeroAndZeroZeroCollapseLeavesIt)
{
  expectMap(run({ 3, 3, 3 }, 0, 0), { 0, 0, 0 });
  // Any max collapse reaches the (only) value: every voxel at or above it becomes 1.
  expectMap(run({ 3, 3, 3 }, 0, 10), { 1, 1, 1 });
  expectMap(run({ 3, 3, 3 }, 50, 0), { 0, 0, 0 });
}

TEST(Normalization, CollapseMinAndMaxHandCase)
{
  // 1..10, n = 10. CollapseMin 20%: k = ceil(0.2 * 10) = 2, cut = 2nd smallest = 2;
  // M <= 2 -> 0. CollapseMax 20%: the 80% quantile, k = 8, cut = 8; M >= 8 -> 1.
  // The rest keep (M - 1) / 9.
  NormalizationSummary s;
  const std::vector<float> out = run({ 5, 1, 2, 3, 4, 6, 7, 8, 9, 10 }, 20, 20, &s);
  expectMap(out, { 4.0 / 9, 0, 0, 2.0 / 9, 3.0 / 9, 5.0 / 9, 6.0 / 9, 1, 1, 1 });
  EXPECT_EQ(s.lowCut, 2.0);
  EXPECT_EQ(s.highCut, 8.0);
  EXPECT_EQ(s.minimum, 1.0);
  EXPECT_EQ(s.maximum, 10.0);
  // Min only: 30% -> k = 3, cut 3.
  expectMap(run({ 1, 2, 3, 4, 5, 6, 7, 8, 9, 10 }, 30, 0),
    { 0, 0, 0, 3.0 / 9, 4.0 / 9, 5.0 / 9, 6.0 / 9, 7.0 / 9, 8.0 / 9, 1 });
  // Max only: 10% -> 90% quantile, k = 9, cut 9.
  expectMap(run({ 1, 2, 3, 4, 5, 6, 7, 8, 9, 10 }, 0, 10),
    { 0, 1.0 / 9, 2.0 / 9, 3.0 / 9, 4.0 / 9, 5.0 / 9, 6.0 / 9, 7.0 / 9, 1, 1 });
}

TEST(Normalization, TiesCollapseTogether)
{
  // Sorted 1 2 2 2 5. CollapseMin 40%: k = 2, cut = 2 -> all three 2s become 0.
  expectMap(run({ 2, 1, 5, 2, 2 }, 40, 0), { 0, 0, 1, 0, 0 });
  // CollapseMin 20%: k = 1, cut = 1 -> only the 1 (already 0); the 2s keep 1/4.
  expectMap(run({ 2, 1, 5, 2, 2 }, 20, 0), { 0.25, 0, 1, 0.25, 0.25 });
  // Sorted 1 3 3 4 5. CollapseMax 40%: the 60% quantile, k = 3, cut = 3 -> 3 3 4 5 -> 1.
  expectMap(run({ 3, 1, 3, 4, 5 }, 0, 40), { 1, 0, 1, 1, 1 });
}

TEST(Normalization, ZeroAndHundredPercent)
{
  const std::vector<float> m = { 4, 1, 3, 2, kNaNf };
  expectMap(run(m, 0, 0), { 1, 0, 2.0 / 3, 1.0 / 3, NAN });
  // CollapseMin 100%: k = n, the cut is the maximum: everything finite becomes 0.
  expectMap(run(m, 100, 0), { 0, 0, 0, 0, NAN });
  // CollapseMax 100%: everything finite becomes 1.
  expectMap(run(m, 0, 100), { 1, 1, 1, 1, NAN });
  // Both: the max collapse is applied last and wins.
  expectMap(run(m, 100, 100), { 1, 1, 1, 1, NAN });
}

TEST(Normalization, OverlappingCollapsesMaxWins)
{
  // 1..5: CollapseMin 60% -> k = 3, cut 3: {1, 2, 3} -> 0. CollapseMax 60% -> the 40%
  // quantile, k = 2, cut 2: {2, 3, 4, 5} -> 1. Overlap {2, 3}: 1.
  expectMap(run({ 1, 2, 3, 4, 5 }, 60, 60), { 0, 1, 1, 1, 1 });
}

TEST(Normalization, QuantileRankIsGuardedAgainstFloatingError)
{
  // 10% of 1000 is exactly k = 100 (0.1 * 1000 in floating point must not become 101).
  std::vector<float> m = oneTo(1000);
  std::shuffle(m.begin(), m.end(), std::mt19937(5));
  NormalizationSummary s;
  std::vector<float> out = run(m, 10, 10, &s);
  EXPECT_EQ(s.lowCut, 100.0);
  EXPECT_EQ(s.highCut, 900.0); // 90% quantile: k = 900
  int zeros = 0, ones = 0;
  for (float v : out)
  {
    zeros += v == 0.0f;
    ones += v == 1.0f;
  }
  EXPECT_EQ(zeros, 100);
  EXPECT_EQ(ones, 101); // 900 ... 1000
  // 7% of 100: 0.07 * 100 = 7.000000000000001 in doubles; k must be 7.
  const std::vector<float> h = oneTo(100);
  EXPECT_EQ(summaryOf(h, 7, 0).lowCut, 7.0);
  // 29% of 100 and 57% of 100 (0.29 * 100 = 28.999999999999996).
  const NormalizationSummary s2957 = summaryOf(h, 29, 57);
  EXPECT_EQ(s2957.lowCut, 29.0);
  EXPECT_EQ(s2957.highCut, 43.0);
  // 0.07% of 10000 is k = 7 and 0.28% is 28, though 0.07 * 10000 / 100 evaluates to
  // 7.000000000000001 and 0.28 * 10000 / 100 to 28.000000000000004.
  const std::vector<float> t = oneTo(10000);
  EXPECT_EQ(summaryOf(t, 0.07, 0).lowCut, 7.0);
  EXPECT_EQ(summaryOf(t, 0.28, 0).lowCut, 28.0);
  // A genuine fraction still rounds up: 10.5% of 100 -> k = 11.
  EXPECT_EQ(summaryOf(h, 10.5, 0).lowCut, 11.0);
}

TEST(Normalization, NegativeValuesAndSignedZeros)
{
  // Sorted -3 -1 -0 +0 2. CollapseMin 60%: k = 3 -> cut is -0 (= 0): four voxels -> 0.
  NormalizationSummary s;
  const std::vector<float> out = run({ 2, -0.0f, -3, 0.0f, -1 }, 60, 0, &s);
  EXPECT_EQ(s.lowCut, 0.0);
  expectMap(out, { 1, 0, 0, 0, 0 });
}

TEST(Normalization, InPlaceAndBadPercentages)
{
  std::vector<float> m = { 0, 5, 10 };
  normalizeAndCollapse(m.data(), 3, 0, 0, m.data());
  expectMap(m, { 0, 0.5, 1 });
  std::vector<float> out(3);
  EXPECT_THROW(normalizeAndCollapse(m.data(), 3, -1, 0, out.data()), std::invalid_argument);
  EXPECT_THROW(normalizeAndCollapse(m.data(), 3, 0, 100.5, out.data()), std::invalid_argument);
  EXPECT_THROW(normalizeAndCollapse(m.data(), 3, NAN, 0, out.data()), std::invalid_argument);
}

TEST(Normalization, AllNaNGivesNaN)
{
  NormalizationSummary s;
  const std::vector<float> out = run({ kNaNf, kInff, kNaNf }, 10, 10, &s);
  expectMap(out, { NAN, NAN, NAN });
  EXPECT_EQ(s.finiteCount, 0);
}

TEST(Normalization, CutsMatchNthElementAndAreThreadIndependent)
{
  std::vector<float> m = randomSamples(500001, 99, std::normal_distribution<float>(0.0f, 3.0f));
  for (auto& v : m)
  {
    v = std::round(v * 16.0f) / 16.0f; // many ties
  }
  m[3] = kNaNf;
  m[10] = -kInff;
  std::vector<float> finite;
  for (float v : m)
  {
    if (std::isfinite(v))
    {
      finite.push_back(v);
    }
  }
  const int64_t n = static_cast<int64_t>(finite.size());
  for (double low : { 0.0, 0.01, 12.5, 33.3, 99.0 })
  {
    for (double high : { 0.0, 5.0, 47.25 })
    {
      setThreadCount(1);
      NormalizationSummary s1;
      const std::vector<float> one = run(m, low, high, &s1);
      if (low > 0)
      {
        const int64_t k = static_cast<int64_t>(std::ceil(low / 100.0 * n - 1e-9));
        std::vector<float> copy = finite;
        std::nth_element(copy.begin(), copy.begin() + (k - 1), copy.end());
        EXPECT_EQ(s1.lowCut, copy[k - 1]) << low;
      }
      if (high > 0)
      {
        const int64_t k = static_cast<int64_t>(std::ceil((100.0 - high) / 100.0 * n - 1e-9));
        std::vector<float> copy = finite;
        std::nth_element(copy.begin(), copy.begin() + (k - 1), copy.end());
        EXPECT_EQ(s1.highCut, copy[k - 1]) << high;
      }
      // Every voxel follows the rule against the cuts.
      const double mn = *std::min_element(finite.begin(), finite.end());
      const double mx = *std::max_element(finite.begin(), finite.end());
      int wrong = 0;
      for (size_t i = 0; i < m.size(); ++i)
      {
        if (!std::isfinite(m[i]))
        {
          wrong += !std::isnan(one[i]);
          continue;
        }
        float e = static_cast<float>((m[i] - mn) / (mx - mn));
        if (low > 0 && m[i] <= s1.lowCut)
        {
          e = 0.0f;
        }
        if (high > 0 && m[i] >= s1.highCut)
        {
          e = 1.0f;
        }
        wrong += std::fabs(one[i] - e) > 1e-6f;
      }
      EXPECT_EQ(wrong, 0) << low << " " << high;
      for (int threads : { 2, 3 })
      {
        setThreadCount(threads);
        NormalizationSummary s2;
        const std::vector<float> many = run(m, low, high, &s2);
        EXPECT_EQ(std::memcmp(one.data(), many.data(), one.size() * sizeof(float)), 0);
        EXPECT_EQ(s1.lowCut, s2.lowCut);
        EXPECT_EQ(s1.highCut, s2.highCut);
      }
    }
  }
  setThreadCount(0);
}

TEST(Normalization, EveryNonFiniteKindBesideTheExtremeFiniteValues)
{
  // The first radix level counts every key without a test and then drops the buckets of
  // -inf, +inf and the NaNs of either sign, which lie just outside those of -FLT_MAX and
  // FLT_MAX. Negative NaNs sort below -inf: counted, they would become the low cut.
  const float big = std::numeric_limits<float>::max();
  const float tiny = std::numeric_limits<float>::denorm_min();
  const float negativeNaN = -std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(std::signbit(negativeNaN));
  std::vector<float> m;
  for (int i = 0; i < 50; ++i)
  {
    m.insert(m.end(), { negativeNaN, -kInff, kInff, kNaNf });
  }
  m.insert(m.end(), { -big, big, -0.0f, 0.0f, tiny, -tiny, 1.0f, -1.0f, 3.0f });
  std::vector<float> finite;
  for (float v : m)
  {
    if (std::isfinite(v))
    {
      finite.push_back(v);
    }
  }
  std::sort(finite.begin(), finite.end());
  const int64_t n = static_cast<int64_t>(finite.size());
  for (int threads : { 1, 3 })
  {
    setThreadCount(threads);
    for (int k = 1; k <= n; ++k)
    {
      // A percentage whose ceil(q n / 100) is k, from both sides.
      const double q = (k - 0.5) * 100.0 / static_cast<double>(n);
      const NormalizationSummary low = summarizeMap(m.data(), m.size(), q, 0.0);
      EXPECT_EQ(low.finiteCount, n);
      EXPECT_EQ(low.minimum, -big);
      EXPECT_EQ(low.maximum, big);
      ASSERT_TRUE(low.lowCollapse);
      EXPECT_EQ(low.lowCut, finite[k - 1]) << "k " << k;
      const NormalizationSummary high = summarizeMap(m.data(), m.size(), 0.0, 100.0 - q);
      ASSERT_TRUE(high.highCollapse);
      EXPECT_EQ(high.highCut, finite[k - 1]) << "k " << k;
    }
    const NormalizationSummary all = summarizeMap(m.data(), m.size(), 0.0, 100.0);
    EXPECT_EQ(all.highCut, -big); // CollapseMax 100: the smallest value
  }
  setThreadCount(0);
}

TEST(Normalization, KeptStatisticsGiveTheSameSummaryForAnyCollapseSequence)
{
  std::vector<float> m = randomSamples(300007, 5, std::gamma_distribution<float>(2.0f, 1.5f));
  for (size_t i = 0; i < m.size(); i += 97)
  {
    m[i] = kNaNf;
  }
  const int64_t n = static_cast<int64_t>(m.size());
  MapStatistics kept;
  const double sequence[][2] = { { 0, 0 }, { 0, 0 }, { 10, 0 }, { 0, 0 }, { 10, 0 }, { 2.5, 7 },
    { 0, 100 }, { 50, 50 }, { 0, 0.001 }, { 99.9, 0 } };
  for (const auto& c : sequence)
  {
    SCOPED_TRACE(std::to_string(c[0]) + " / " + std::to_string(c[1]));
    const bool hadHistogram = !kept.keyHistogram.empty();
    const NormalizationSummary fresh = summarizeMap(m.data(), n, c[0], c[1]);
    const NormalizationSummary reused = summarizeMap(m.data(), n, c[0], c[1], nullptr, &kept);
    EXPECT_TRUE(kept.valid);
    // The histogram is made once, by the first collapse, and kept.
    EXPECT_EQ(!kept.keyHistogram.empty(), hadHistogram || c[0] > 0 || c[1] > 0);
    EXPECT_EQ(fresh.minimum, reused.minimum);
    EXPECT_EQ(fresh.maximum, reused.maximum);
    EXPECT_EQ(fresh.finiteCount, reused.finiteCount);
    EXPECT_EQ(fresh.lowCollapse, reused.lowCollapse);
    EXPECT_EQ(fresh.highCollapse, reused.highCollapse);
    EXPECT_EQ(fresh.lowCut, reused.lowCut);
    EXPECT_EQ(fresh.highCut, reused.highCut);
  }
  // The statistics are what is reused: a changed map without clear() keeps the old range
  // (the caller's contract), and clear() takes the new one.
  std::vector<float> changed = m;
  changed[1] = -5.0f;
  EXPECT_GT(summarizeMap(changed.data(), n, 10, 0, nullptr, &kept).minimum, -5.0);
  kept.clear();
  EXPECT_FALSE(kept.valid);
  const NormalizationSummary after = summarizeMap(changed.data(), n, 10, 0, nullptr, &kept);
  EXPECT_EQ(after.minimum, -5.0);
  EXPECT_EQ(after.lowCut, summarizeMap(changed.data(), n, 10, 0).lowCut);
}

// normalizedRange is the output's range without a pass over it: exactly the smallest and
// largest finite value that applyNormalization writes, for constant maps, extreme and
// nearly equal values, non-finite voxels and every kind of collapse; false for no finite
// value.
TEST(Normalization, NormalizedRangeIsTheOutputsRange)
{
  std::mt19937 rng(11);
  std::vector<std::vector<float>> maps = { { 3.0f, 3.0f, 3.0f },
    { -2.0f },
    { 1.0f, 2.0f },
    { kNaNf, 5.0f, kInff, 5.0f, -kInff },
    { 1e-38f, 3e38f, -3e38f, 0.0f, -0.0f },
    { 1.0f, std::nextafter(1.0f, 2.0f), 1.0f } };
  for (int k = 0; k < 40; ++k)
  {
    const float offset = std::ldexp(1.0f, static_cast<int>(rng() % 120) - 60);
    const float spread = std::ldexp(1.0f, static_cast<int>(rng() % 60) - 40);
    std::vector<float> m(1 + rng() % 300);
    for (float& v : m)
    {
      v = offset + spread * static_cast<float>(rng() % 1000) / 999.0f;
      v = rng() % 17 == 0 ? kNaNf : (rng() % 29 == 0 ? -kInff : v);
    }
    maps.push_back(m);
  }
  const double collapses[][2] = {
    { 0, 0 }, { 5, 0 }, { 0, 5 }, { 10, 20 }, { 50, 50 }, { 100, 0 }, { 0, 100 }
  };
  int checked = 0;
  for (const std::vector<float>& m : maps)
  {
    for (const auto& c : collapses)
    {
      NormalizationSummary summary;
      const std::vector<float> out = run(m, c[0], c[1], &summary);
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (float v : out)
      {
        if (std::isfinite(v))
        {
          lo = std::min(lo, double(v));
          hi = std::max(hi, double(v));
        }
      }
      double range[2] = { -5.0, -5.0 };
      const bool known = normalizedRange(summary, range);
      EXPECT_EQ(known, lo <= hi) << "map of " << m.size() << ", collapse " << c[0] << "/" << c[1];
      if (known)
      {
        EXPECT_EQ(range[0], lo) << "map of " << m.size() << ", collapse " << c[0] << "/" << c[1];
        EXPECT_EQ(range[1], hi) << "map of " << m.size() << ", collapse " << c[0] << "/" << c[1];
        ++checked;
      }
      else
      {
        EXPECT_EQ(range[0], -5.0); // untouched
      }
    }
  }
  EXPECT_GT(checked, 250);
  double range[2] = { -5.0, -5.0 };
  EXPECT_FALSE(normalizedRange(summaryOf({ kNaNf, kInff }, 0.0, 0.0), range));
}

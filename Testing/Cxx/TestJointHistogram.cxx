// SPDX-License-Identifier: BSD-3-Clause
// SPEC section 3: n(i,j) over the voxels valid in both models.
#include "JointHistogram.h"
#include "ParallelFor.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using namespace infofusion;

namespace
{
const float kNaNf = std::numeric_limits<float>::quiet_NaN();
const float kInff = std::numeric_limits<float>::infinity();

QuantizedModel quantized(const std::vector<float>& v, int bins)
{
  QuantizedModel m;
  quantize(v.data(), nullptr, static_cast<int64_t>(v.size()), bins, m);
  return m;
}

/// Random bins (a share of them invalid) for comparing against plain counting.
QuantizedModel randomModel(int64_t count, int bins, unsigned seed, double invalidShare)
{
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> bin(0, bins - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  QuantizedModel m;
  m.binCount = bins;
  m.bins.resize(count);
  for (auto& b : m.bins)
  {
    // Long runs of bin 0, like a volume's background, then noise.
    b = unit(rng) < invalidShare ? kInvalidBin : static_cast<uint16_t>(bin(rng));
  }
  for (int64_t i = 0; i < count / 5; ++i)
  {
    m.bins[i] = 0;
  }
  return m;
}

std::vector<uint64_t> naiveCounts(const QuantizedModel& a, const QuantizedModel& b)
{
  std::vector<uint64_t> n(static_cast<size_t>(a.binCount) * b.binCount, 0);
  for (size_t v = 0; v < a.bins.size(); ++v)
  {
    if (a.bins[v] != kInvalidBin && b.bins[v] != kInvalidBin)
    {
      ++n[static_cast<size_t>(a.bins[v]) * b.binCount + b.bins[v]];
    }
  }
  return n;
}
} // namespace

TEST(JointHistogram, HandCaseEveryEntry)
{
  // 8 voxels. A (2 bins over [0, 1]): bins 0 0 0 1 1 1 - 1 (0.5 -> floor(1) = 1).
  // B (3 bins over [0, 2]): bins 0 0 1 1 2 2 1 -. Voxel 6 (A NaN) and 7 (B inf) drop out.
  const std::vector<float> a = { 0, 0, 0, 1, 1, 1, kNaNf, 0.5f };
  const std::vector<float> b = { 0, 0, 1, 1, 2, 2, 1, kInff };
  const QuantizedModel qa = quantized(a, 2);
  const QuantizedModel qb = quantized(b, 3);
  ASSERT_EQ(qa.bins, (std::vector<uint16_t>{ 0, 0, 0, 1, 1, 1, kInvalidBin, 1 }));
  ASSERT_EQ(qb.bins, (std::vector<uint16_t>{ 0, 0, 1, 1, 2, 2, 1, kInvalidBin }));
  JointHistogram h;
  computeJointHistogram(qa, qb, h);
  EXPECT_EQ(h.binsA, 2);
  EXPECT_EQ(h.binsB, 3);
  ASSERT_EQ(h.counts.size(), 6u);
  // n = [[2, 1, 0], [0, 1, 2]]
  EXPECT_EQ(h.at(0, 0), 2u);
  EXPECT_EQ(h.at(0, 1), 1u);
  EXPECT_EQ(h.at(0, 2), 0u);
  EXPECT_EQ(h.at(1, 0), 0u);
  EXPECT_EQ(h.at(1, 1), 1u);
  EXPECT_EQ(h.at(1, 2), 2u);
  EXPECT_EQ(h.total, 6u);
  // Swapping the models transposes the table.
  JointHistogram t;
  computeJointHistogram(qb, qa, t);
  EXPECT_EQ(t.binsA, 3);
  for (int i = 0; i < 2; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      EXPECT_EQ(t.at(j, i), h.at(i, j));
    }
  }
}

TEST(JointHistogram, TwoByTwoVolume)
{
  // A 2x2x1 pair, 2 bins each: A = 0 1 / 1 1 -> bins 0 1 1 1; B = 5 5 / 9 5 -> 0 0 1 0.
  const std::vector<float> a = { 0, 1, 1, 1 };
  const std::vector<float> b = { 5, 5, 9, 5 };
  JointHistogram h;
  computeJointHistogram(quantized(a, 2), quantized(b, 2), h);
  EXPECT_EQ(h.at(0, 0), 1u); // voxel 0
  EXPECT_EQ(h.at(0, 1), 0u);
  EXPECT_EQ(h.at(1, 0), 2u); // voxels 1, 3
  EXPECT_EQ(h.at(1, 1), 1u); // voxel 2
  EXPECT_EQ(h.total, 4u);
}

TEST(JointHistogram, MismatchedSizesOrUnquantizedModelsThrow)
{
  const QuantizedModel a = quantized({ 0, 1, 2 }, 2);
  const QuantizedModel b = quantized({ 0, 1 }, 2);
  JointHistogram h;
  EXPECT_THROW(computeJointHistogram(a, b, h), std::invalid_argument);
  QuantizedModel empty;
  empty.bins.assign(3, 0);
  EXPECT_THROW(computeJointHistogram(a, empty, h), std::invalid_argument);
}

TEST(JointHistogram, NoVoxelValidInBothGivesAnEmptyTable)
{
  const QuantizedModel a = quantized({ 0, 1, kNaNf }, 2);
  const QuantizedModel b = quantized({ kNaNf, kNaNf, 3 }, 2);
  JointHistogram h;
  computeJointHistogram(a, b, h);
  EXPECT_EQ(h.total, 0u);
  for (uint64_t n : h.counts)
  {
    EXPECT_EQ(n, 0u);
  }
}

TEST(JointHistogram, MatchesPlainCountingForEverySizeAndThreadCount)
{
  // 256 bins use per-thread tables; 2048 x 2048 and 4096 x 4096 count by rows.
  const int64_t count = 400003; // odd, so the interleaved kernel has a tail
  for (int bins : { 2, 3, 256, 2048, 4096 })
  {
    const QuantizedModel a = randomModel(count, bins, 11u + bins, 0.05);
    const QuantizedModel b = randomModel(count, bins == 3 ? 5 : bins, 97u + bins, 0.02);
    const std::vector<uint64_t> expected = naiveCounts(a, b);
    uint64_t expectedTotal = 0;
    for (uint64_t n : expected)
    {
      expectedTotal += n;
    }
    for (int threads : { 1, 2, 3 })
    {
      setThreadCount(threads);
      JointHistogram h;
      computeJointHistogram(a, b, h);
      EXPECT_TRUE(h.counts == expected) << "bins " << bins << " threads " << threads;
      EXPECT_EQ(h.total, expectedTotal);
    }
  }
  setThreadCount(0);
}

TEST(JointHistogram, ReusesStorage)
{
  const QuantizedModel a = randomModel(10000, 64, 1, 0.0);
  const QuantizedModel b = randomModel(10000, 64, 2, 0.0);
  JointHistogram h;
  computeJointHistogram(a, b, h);
  const uint64_t* storage = h.counts.data();
  const std::vector<uint64_t> first = h.counts;
  computeJointHistogram(a, b, h);
  EXPECT_EQ(h.counts.data(), storage);
  EXPECT_EQ(h.counts, first); // recounted from zero, not accumulated
  EXPECT_EQ(h.total, 10000u);
}

// SPDX-License-Identifier: BSD-3-Clause
// SPEC section 3: per-bin CE and MI of the registration channel, the global entropies,
// and their mapping to voxels.
#include "ChannelMeasures.h"
#include "ParallelFor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using namespace infofusion;

namespace
{
const float kNaNf = std::numeric_limits<float>::quiet_NaN();
const float kInff = std::numeric_limits<float>::infinity();
constexpr double kTight = 1e-12;

double lg(double x)
{
  return std::log2(x);
}

QuantizedModel quantized(const std::vector<float>& v, int bins)
{
  QuantizedModel m;
  quantize(v.data(), nullptr, static_cast<int64_t>(v.size()), bins, m);
  return m;
}

struct HandCase
{
  // Same as TestJointHistogram's hand case: n = [[2, 1, 0], [0, 1, 2]], total 6;
  // voxel 6 has A = NaN and voxel 7 has B = inf.
  std::vector<float> a = { 0, 0, 0, 1, 1, 1, kNaNf, 0.5f };
  std::vector<float> b = { 0, 0, 1, 1, 2, 2, 1, kInff };
  QuantizedModel qa = quantized(a, 2);
  QuantizedModel qb = quantized(b, 3);
  JointHistogram h;
  ChannelMeasures m;
  HandCase()
  {
    computeJointHistogram(qa, qb, h);
    computeChannelMeasures(h, m);
  }
};
} // namespace

TEST(ChannelMeasures, HandCasePerBinTables)
{
  HandCase c;
  const ChannelMeasures& m = c.m;
  // p(i) = 3/6, 3/6; p(j) = 2/6, 2/6, 2/6.
  ASSERT_EQ(m.probabilityA.size(), 2u);
  ASSERT_EQ(m.probabilityB.size(), 3u);
  EXPECT_NEAR(m.probabilityA[0], 0.5, kTight);
  EXPECT_NEAR(m.probabilityA[1], 0.5, kTight);
  for (int j = 0; j < 3; ++j)
  {
    EXPECT_NEAR(m.probabilityB[j], 1.0 / 3.0, kTight);
  }
  // CE_A(i) = H(B | a=i): p(j|0) = (2/3, 1/3, 0), p(j|1) = (0, 1/3, 2/3).
  const double ceA = -(2.0 / 3) * lg(2.0 / 3) - (1.0 / 3) * lg(1.0 / 3);
  EXPECT_NEAR(m.conditionalEntropyPerBinA[0], ceA, kTight);
  EXPECT_NEAR(m.conditionalEntropyPerBinA[1], ceA, kTight);
  // CE_B(j) = H(A | b=j): p(i|0) = (1, 0), p(i|1) = (1/2, 1/2), p(i|2) = (0, 1).
  EXPECT_NEAR(m.conditionalEntropyPerBinB[0], 0.0, kTight);
  EXPECT_NEAR(m.conditionalEntropyPerBinB[1], -0.5 * lg(0.5) - 0.5 * lg(0.5), kTight);
  EXPECT_NEAR(m.conditionalEntropyPerBinB[2], 0.0, kTight);
  // MI_A(0) = (2/3) log((2/3)/(1/3)) + (1/3) log((1/3)/(1/3)) = 2/3; MI_A(1) likewise.
  const double miA = (2.0 / 3) * lg((2.0 / 3) / (1.0 / 3)) + (1.0 / 3) * lg((1.0 / 3) / (1.0 / 3));
  EXPECT_NEAR(m.mutualInformationPerBinA[0], miA, kTight);
  EXPECT_NEAR(m.mutualInformationPerBinA[1], miA, kTight);
  EXPECT_NEAR(miA, 2.0 / 3.0, kTight);
  // MI_B(0) = 1 log(1 / (1/2)) = 1; MI_B(1) = 2 (1/2) log((1/2)/(1/2)) = 0; MI_B(2) = 1.
  EXPECT_NEAR(m.mutualInformationPerBinB[0], 1.0 * lg(1.0 / 0.5), kTight);
  EXPECT_NEAR(m.mutualInformationPerBinB[1], 0.5 * lg(0.5 / 0.5) + 0.5 * lg(0.5 / 0.5), kTight);
  EXPECT_NEAR(m.mutualInformationPerBinB[2], 1.0, kTight);
}

TEST(ChannelMeasures, HandCaseGlobals)
{
  HandCase c;
  const ChannelMeasures& m = c.m;
  const double hA = -0.5 * lg(0.5) - 0.5 * lg(0.5);                              // 1
  const double hB = -3 * (1.0 / 3) * lg(1.0 / 3);                                // log2 3
  const double hAB = -2 * (1.0 / 3) * lg(1.0 / 3) - 2 * (1.0 / 6) * lg(1.0 / 6); // log2 3 + 1/3
  EXPECT_NEAR(m.entropyA, hA, kTight);
  EXPECT_NEAR(m.entropyB, hB, kTight);
  EXPECT_NEAR(m.jointEntropy, hAB, kTight);
  EXPECT_NEAR(m.jointEntropy, lg(3) + 1.0 / 3, kTight);
  EXPECT_NEAR(m.conditionalEntropyBgivenA, hAB - hA, kTight); // log2 3 - 2/3
  EXPECT_NEAR(m.conditionalEntropyAgivenB, hAB - hB, kTight); // 1/3
  EXPECT_NEAR(m.conditionalEntropyAgivenB, 1.0 / 3, kTight);
  EXPECT_NEAR(m.mutualInformation, hA + hB - hAB, kTight); // 2/3
  EXPECT_NEAR(m.mutualInformation, 2.0 / 3, kTight);
}

TEST(ChannelMeasures, HandCaseMapsToVoxels)
{
  HandCase c;
  std::vector<float> ceA(8), miB(8);
  mapPerBinToVoxels(c.qa, c.qb, c.m.conditionalEntropyPerBinA, ceA.data());
  mapPerBinToVoxels(c.qb, c.qa, c.m.mutualInformationPerBinB, miB.data());
  const float ce = static_cast<float>(-(2.0 / 3) * lg(2.0 / 3) - (1.0 / 3) * lg(1.0 / 3));
  for (int v = 0; v < 6; ++v)
  {
    EXPECT_FLOAT_EQ(ceA[v], ce) << v;
  }
  // B bins 0 0 1 1 2 2: MI_B = 1 1 0 0 1 1.
  const float expectedMiB[6] = { 1, 1, 0, 0, 1, 1 };
  for (int v = 0; v < 6; ++v)
  {
    EXPECT_NEAR(miB[v], expectedMiB[v], 1e-6) << v;
  }
  // Voxel 6 (A invalid) and 7 (B invalid) are NaN in every map.
  EXPECT_TRUE(std::isnan(ceA[6]));
  EXPECT_TRUE(std::isnan(ceA[7]));
  EXPECT_TRUE(std::isnan(miB[6]));
  EXPECT_TRUE(std::isnan(miB[7]));

  // The four-in-one pass gives the same bits.
  std::vector<float> f[4];
  for (auto& x : f)
  {
    x.assign(8, 0.0f);
  }
  mapChannelMeasuresToVoxels(c.qa, c.qb, c.m, f[0].data(), f[1].data(), f[2].data(), f[3].data());
  std::vector<float> g[4];
  for (auto& x : g)
  {
    x.assign(8, 0.0f);
  }
  mapPerBinToVoxels(c.qa, c.qb, c.m.conditionalEntropyPerBinA, g[0].data());
  mapPerBinToVoxels(c.qb, c.qa, c.m.conditionalEntropyPerBinB, g[1].data());
  mapPerBinToVoxels(c.qa, c.qb, c.m.mutualInformationPerBinA, g[2].data());
  mapPerBinToVoxels(c.qb, c.qa, c.m.mutualInformationPerBinB, g[3].data());
  for (int k = 0; k < 4; ++k)
  {
    EXPECT_EQ(std::memcmp(f[k].data(), g[k].data(), 8 * sizeof(float)), 0) << k;
  }
  // A null output is skipped.
  EXPECT_NO_THROW(
    mapChannelMeasuresToVoxels(c.qa, c.qb, c.m, nullptr, f[1].data(), nullptr, nullptr));
}

TEST(ChannelMeasures, EmptyBinGetsNaN)
{
  // A over [0, 2] with 3 bins: 0 -> 0, 2 -> 2; bin 1 is empty.
  const QuantizedModel a = quantized({ 0, 0, 2, 2 }, 3);
  const QuantizedModel b = quantized({ 0, 1, 0, 1 }, 2);
  JointHistogram h;
  computeJointHistogram(a, b, h);
  ChannelMeasures m;
  computeChannelMeasures(h, m);
  EXPECT_TRUE(std::isnan(m.conditionalEntropyPerBinA[1]));
  EXPECT_TRUE(std::isnan(m.mutualInformationPerBinA[1]));
  EXPECT_EQ(m.probabilityA[1], 0.0);
  // Bins 0 and 2 each hold B = (1/2, 1/2): CE = 1, MI = 0.
  EXPECT_NEAR(m.conditionalEntropyPerBinA[0], 1.0, kTight);
  EXPECT_NEAR(m.conditionalEntropyPerBinA[2], 1.0, kTight);
  EXPECT_NEAR(m.mutualInformationPerBinA[0], 0.0, kTight);
  EXPECT_NEAR(m.mutualInformation, 0.0, kTight);
}

TEST(ChannelMeasures, ConstantModel)
{
  // A constant: bin 0 everywhere. B bins 0 0 0 1 (2 bins over [0, 1]).
  const QuantizedModel a = quantized({ 7, 7, 7, 7 }, 8);
  const QuantizedModel b = quantized({ 0, 0, 0, 1 }, 2);
  JointHistogram h;
  computeJointHistogram(a, b, h);
  EXPECT_EQ(h.at(0, 0), 3u);
  EXPECT_EQ(h.at(0, 1), 1u);
  ChannelMeasures m;
  computeChannelMeasures(h, m);
  const double hB = -0.75 * lg(0.75) - 0.25 * lg(0.25);
  EXPECT_NEAR(m.entropyA, 0.0, kTight);
  EXPECT_NEAR(m.entropyB, hB, kTight);
  EXPECT_NEAR(m.conditionalEntropyBgivenA, hB, kTight);
  EXPECT_NEAR(m.conditionalEntropyAgivenB, 0.0, kTight);
  EXPECT_NEAR(m.mutualInformation, 0.0, kTight);
  EXPECT_NEAR(m.conditionalEntropyPerBinA[0], hB, kTight); // H(B | a = 0) = H(B)
  EXPECT_NEAR(m.mutualInformationPerBinA[0], 0.0, kTight);
  for (int i = 1; i < 8; ++i)
  {
    EXPECT_TRUE(std::isnan(m.conditionalEntropyPerBinA[i])) << i;
  }
  EXPECT_NEAR(m.conditionalEntropyPerBinB[0], 0.0, kTight);
  EXPECT_NEAR(m.conditionalEntropyPerBinB[1], 0.0, kTight);
  EXPECT_NEAR(m.mutualInformationPerBinB[0], 0.0, kTight);
  EXPECT_NEAR(m.mutualInformationPerBinB[1], 0.0, kTight);
}

TEST(ChannelMeasures, EmptyOrMalformedHistogramThrows)
{
  JointHistogram h;
  h.binsA = 2;
  h.binsB = 2;
  h.counts.assign(4, 0);
  h.total = 0;
  ChannelMeasures m;
  EXPECT_THROW(computeChannelMeasures(h, m), std::invalid_argument);
  h.counts.assign(3, 1);
  h.total = 3;
  EXPECT_THROW(computeChannelMeasures(h, m), std::invalid_argument);
  // Mapping with mismatched models or a short table throws.
  const QuantizedModel a = quantized({ 0, 1, 2 }, 3);
  const QuantizedModel b = quantized({ 0, 1 }, 2);
  std::vector<float> out(3);
  EXPECT_THROW(mapPerBinToVoxels(a, b, { 0, 0, 0 }, out.data()), std::invalid_argument);
  EXPECT_THROW(mapPerBinToVoxels(a, a, { 0, 0 }, out.data()), std::invalid_argument);
}

TEST(ChannelMeasures, IdentitiesOnRandomData)
{
  std::mt19937 rng(3);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::vector<float> a(20000), b(20000);
  for (size_t v = 0; v < a.size(); ++v)
  {
    a[v] = normal(rng);
    b[v] = 0.6f * a[v] + 0.4f * normal(rng);
  }
  for (int bins : { 2, 17, 256 })
  {
    JointHistogram h;
    computeJointHistogram(quantized(a, bins), quantized(b, bins), h);
    ChannelMeasures m;
    computeChannelMeasures(h, m);
    double ceA = 0, miA = 0, ceB = 0, miB = 0;
    for (int i = 0; i < bins; ++i)
    {
      if (m.probabilityA[i] > 0)
      {
        ceA += m.probabilityA[i] * m.conditionalEntropyPerBinA[i];
        miA += m.probabilityA[i] * m.mutualInformationPerBinA[i];
      }
      if (m.probabilityB[i] > 0)
      {
        ceB += m.probabilityB[i] * m.conditionalEntropyPerBinB[i];
        miB += m.probabilityB[i] * m.mutualInformationPerBinB[i];
      }
    }
    EXPECT_NEAR(ceA, m.conditionalEntropyBgivenA, 1e-9);
    EXPECT_NEAR(miA, m.mutualInformation, 1e-9);
    EXPECT_NEAR(m.mutualInformation, m.entropyB - m.conditionalEntropyBgivenA, 1e-9);
    EXPECT_NEAR(ceB, m.conditionalEntropyAgivenB, 1e-9);
    EXPECT_NEAR(miB, m.mutualInformation, 1e-9);
    EXPECT_NEAR(m.mutualInformation, m.entropyA - m.conditionalEntropyAgivenB, 1e-9);
    EXPECT_GT(m.mutualInformation, 0.1); // strongly correlated
  }
}

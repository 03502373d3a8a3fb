// SPDX-License-Identifier: BSD-3-Clause
// SPEC section 3: per-bin CE and MI of the registration channel, the global entropies,
// and their mapping to voxels.
#include "ChannelMeasures.h"
#include "ParallelFor.h"

#include "ChannelIdentities.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using namespace infofusion;
using channel_identities::average;
using channel_identities::expectChannelIdentities;
using channel_identities::expectSpecificInformationIdentities;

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

/// 20000 voxels: A standard normal, B = f(A, standard normal noise), drawn in that order.
template <typename F>
void correlatedPair(unsigned seed, F f, std::vector<float>& a, std::vector<float>& b)
{
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  a.resize(20000);
  b.resize(20000);
  for (size_t v = 0; v < a.size(); ++v)
  {
    a[v] = normal(rng);
    b[v] = f(a[v], normal(rng));
  }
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
  std::vector<float> a, b;
  correlatedPair(
    3, [](float x, float noise) { return 0.6f * x + 0.4f * noise; }, a, b);
  for (int bins : { 2, 17, 256 })
  {
    JointHistogram h;
    computeJointHistogram(quantized(a, bins), quantized(b, bins), h);
    ChannelMeasures m;
    computeChannelMeasures(h, m);
    SCOPED_TRACE(std::to_string(bins) + " bins");
    expectChannelIdentities(m, 1e-9);
    EXPECT_GT(m.mutualInformation, 0.1); // strongly correlated
  }
}

// ---------------------------------------------------------------------------------------
// SPEC section 11: the specific informations I2(x) = H(Y) - H(Y|x) and
// I3(x) = sum_y p(y|x) I2(y), per bin of A against B and of B against A.
namespace
{
ChannelMeasures measuresOf(const JointHistogram& h)
{
  ChannelMeasures m;
  computeChannelMeasures(h, m);
  computeSpecificInformations(h, m);
  return m;
}

JointHistogram histogramOf(int binsA, int binsB, const std::vector<uint64_t>& counts)
{
  JointHistogram h;
  h.binsA = binsA;
  h.binsB = binsB;
  h.counts = counts;
  h.total = 0;
  for (uint64_t n : counts)
  {
    h.total += n;
  }
  return h;
}

/// One model's side of the channel: its bins' probabilities, I2 and I3, and its entropy.
struct Side
{
  const std::vector<double>& p;
  const std::vector<double>& i2;
  const std::vector<double>& i3;
  double entropy;
};

Side sideA(const ChannelMeasures& m)
{
  return {
    m.probabilityA, m.specificInformation2PerBinA, m.specificInformation3PerBinA, m.entropyA
  };
}

Side sideB(const ChannelMeasures& m)
{
  return {
    m.probabilityB, m.specificInformation2PerBinB, m.specificInformation3PerBinB, m.entropyB
  };
}

/// SPEC 11's definitions for every bin x of model X against the other model Y, from the
/// joint counts count(x, y) of `total` voxels: I2(x) = H(Y) - H(Y|x) and
/// I3(x) = sum_y p(y|x) I2(y), both NaN on an empty bin. Returns how many bins it checked.
template <typename Count>
int expectSpecificInformationDefinitions(const Side& x, const Side& y, Count count, double total)
{
  int checked = 0;
  for (size_t i = 0; i < x.p.size(); ++i)
  {
    if (x.p[i] == 0)
    {
      EXPECT_TRUE(std::isnan(x.i2[i])) << i;
      EXPECT_TRUE(std::isnan(x.i3[i])) << i;
      continue;
    }
    double hYgivenX = 0.0, i3 = 0.0;
    for (size_t j = 0; j < y.p.size(); ++j)
    {
      const double pyx = static_cast<double>(count(int(i), int(j))) / (x.p[i] * total);
      if (pyx > 0)
      {
        hYgivenX -= pyx * lg(pyx);
        i3 += pyx * y.i2[j];
      }
    }
    EXPECT_NEAR(x.i2[i], y.entropy - hYgivenX, 1e-9) << i;
    EXPECT_NEAR(x.i3[i], i3, 1e-9) << i;
    ++checked;
  }
  return checked;
}
} // namespace

TEST(ChannelMeasures, HandCaseSpecificInformations)
{
  HandCase c;
  computeSpecificInformations(c.h, c.m);
  const ChannelMeasures& m = c.m;
  ASSERT_EQ(m.specificInformation2PerBinA.size(), 2u);
  ASSERT_EQ(m.specificInformation3PerBinA.size(), 2u);
  ASSERT_EQ(m.specificInformation2PerBinB.size(), 3u);
  ASSERT_EQ(m.specificInformation3PerBinB.size(), 3u);
  // H(B) = log2 3 and H(B | a=i) = log2 3 - 2/3 for both rows: I2_A = 2/3, 2/3.
  EXPECT_NEAR(m.specificInformation2PerBinA[0], 2.0 / 3, kTight);
  EXPECT_NEAR(m.specificInformation2PerBinA[1], 2.0 / 3, kTight);
  // H(A) = 1 and H(A | b=j) = 0, 1, 0: I2_B = 1, 0, 1.
  EXPECT_NEAR(m.specificInformation2PerBinB[0], 1.0, kTight);
  EXPECT_NEAR(m.specificInformation2PerBinB[1], 0.0, kTight);
  EXPECT_NEAR(m.specificInformation2PerBinB[2], 1.0, kTight);
  // I3_A(0) = (2/3) I2_B(0) + (1/3) I2_B(1) = 2/3; I3_A(1) = (1/3) 0 + (2/3) 1 = 2/3.
  EXPECT_NEAR(m.specificInformation3PerBinA[0], 2.0 / 3, kTight);
  EXPECT_NEAR(m.specificInformation3PerBinA[1], 2.0 / 3, kTight);
  // I3_B(0) = I2_A(0), I3_B(1) = (I2_A(0) + I2_A(1)) / 2, I3_B(2) = I2_A(1): all 2/3.
  for (int j = 0; j < 3; ++j)
  {
    EXPECT_NEAR(m.specificInformation3PerBinB[j], 2.0 / 3, kTight) << j;
  }

  // The maps: one pass, the same bits as a per-bin mapping of each table; NaN on the
  // voxels not valid in both (6: A NaN, 7: B inf).
  std::vector<float> f[4], g[4];
  for (int k = 0; k < 4; ++k)
  {
    f[k].assign(8, 0.0f);
    g[k].assign(8, 0.0f);
  }
  mapSpecificInformationsToVoxels(
    c.qa, c.qb, m, f[0].data(), f[1].data(), f[2].data(), f[3].data());
  mapPerBinToVoxels(c.qa, c.qb, m.specificInformation2PerBinA, g[0].data());
  mapPerBinToVoxels(c.qb, c.qa, m.specificInformation2PerBinB, g[1].data());
  mapPerBinToVoxels(c.qa, c.qb, m.specificInformation3PerBinA, g[2].data());
  mapPerBinToVoxels(c.qb, c.qa, m.specificInformation3PerBinB, g[3].data());
  for (int k = 0; k < 4; ++k)
  {
    EXPECT_EQ(std::memcmp(f[k].data(), g[k].data(), 8 * sizeof(float)), 0) << k;
    EXPECT_TRUE(std::isnan(f[k][6])) << k;
    EXPECT_TRUE(std::isnan(f[k][7])) << k;
  }
  // B bins 0 0 1 1 2 2: I2_B = 1 1 0 0 1 1.
  const float expectedI2B[6] = { 1, 1, 0, 0, 1, 1 };
  for (int v = 0; v < 6; ++v)
  {
    EXPECT_NEAR(f[1][v], expectedI2B[v], 1e-6) << v;
    EXPECT_NEAR(f[0][v], 2.0 / 3, 1e-6) << v;
  }
  // A null output is skipped.
  EXPECT_NO_THROW(
    mapSpecificInformationsToVoxels(c.qa, c.qb, m, nullptr, nullptr, f[2].data(), nullptr));
}

TEST(ChannelMeasures, SpecificInformation2CanBeNegative)
{
  // B is almost always 0 (H(B) small), but where A is 1 it is 0 or 1 evenly: H(B | a=1) = 1
  // bit, more than H(B), so I2_A(1) < 0, while I1 = MI_A(1) stays >= 0.
  const JointHistogram h = histogramOf(2, 2, { 100, 0, 1, 1 });
  const ChannelMeasures m = measuresOf(h);
  const double pb1 = 1.0 / 102;
  const double hB = -(1 - pb1) * lg(1 - pb1) - pb1 * lg(pb1);
  EXPECT_NEAR(m.entropyB, hB, kTight);
  EXPECT_NEAR(m.conditionalEntropyPerBinA[1], 1.0, kTight);
  EXPECT_NEAR(m.specificInformation2PerBinA[1], hB - 1.0, kTight);
  EXPECT_LT(m.specificInformation2PerBinA[1], -0.8);
  EXPECT_GE(m.mutualInformationPerBinA[1], 0.0);
  EXPECT_GT(m.specificInformation2PerBinA[0], 0.0); // H(B | a=0) = 0
  // The identity holds with the negative term.
  expectSpecificInformationIdentities(m, 1e-12);
  // The map carries the negative value.
  const QuantizedModel a = quantized({ 0, 1, 1 }, 2);
  const QuantizedModel b = quantized({ 0, 0, 1 }, 2);
  std::vector<float> i2A(3);
  mapSpecificInformationsToVoxels(a, b, m, i2A.data(), nullptr, nullptr, nullptr);
  EXPECT_EQ(i2A[1], static_cast<float>(hB - 1.0));
  EXPECT_LT(i2A[1], 0.0f);
}

TEST(ChannelMeasures, SpecificInformationsEmptyBinsAndConstantModel)
{
  // A over [0, 2] with 3 bins: bin 1 is empty, so its I2 and I3 are NaN (like CE and MI).
  const QuantizedModel a = quantized({ 0, 0, 2, 2 }, 3);
  const QuantizedModel b = quantized({ 0, 1, 0, 1 }, 2);
  JointHistogram h;
  computeJointHistogram(a, b, h);
  const ChannelMeasures m = measuresOf(h);
  EXPECT_TRUE(std::isnan(m.specificInformation2PerBinA[1]));
  EXPECT_TRUE(std::isnan(m.specificInformation3PerBinA[1]));
  // Independent models: every specific information is 0.
  for (int i : { 0, 2 })
  {
    EXPECT_NEAR(m.specificInformation2PerBinA[i], 0.0, kTight);
    EXPECT_NEAR(m.specificInformation3PerBinA[i], 0.0, kTight);
  }
  for (int j : { 0, 1 })
  {
    EXPECT_NEAR(m.specificInformation2PerBinB[j], 0.0, kTight);
    EXPECT_NEAR(m.specificInformation3PerBinB[j], 0.0, kTight);
  }
  // An empty bin of B (B over [0, 2], nothing in bin 1) is NaN too.
  const QuantizedModel b3 = quantized({ 0, 2, 2, 0 }, 3);
  computeJointHistogram(a, b3, h);
  const ChannelMeasures m3 = measuresOf(h);
  EXPECT_TRUE(std::isnan(m3.specificInformation2PerBinB[1]));
  EXPECT_TRUE(std::isnan(m3.specificInformation3PerBinB[1]));
  EXPECT_FALSE(std::isnan(m3.specificInformation3PerBinB[0]));
  // A constant model: H(A) = 0, so I2_B = 0 - H(A|b) = 0, and I2_A(0) = H(B) - H(B) = 0.
  const QuantizedModel c = quantized({ 7, 7, 7, 7 }, 8);
  const QuantizedModel d = quantized({ 0, 0, 0, 1 }, 2);
  computeJointHistogram(c, d, h);
  const ChannelMeasures mc = measuresOf(h);
  EXPECT_NEAR(mc.specificInformation2PerBinA[0], 0.0, kTight);
  EXPECT_NEAR(mc.specificInformation3PerBinA[0], 0.0, kTight);
  EXPECT_NEAR(mc.specificInformation2PerBinB[0], 0.0, kTight);
  EXPECT_NEAR(mc.specificInformation3PerBinB[1], 0.0, kTight);
  for (int i = 1; i < 8; ++i)
  {
    EXPECT_TRUE(std::isnan(mc.specificInformation2PerBinA[i])) << i;
    EXPECT_TRUE(std::isnan(mc.specificInformation3PerBinA[i])) << i;
  }
}

TEST(ChannelMeasures, SpecificInformationsArgumentChecks)
{
  HandCase c;
  // Not made by computeChannelMeasures of this histogram: refused.
  ChannelMeasures fresh;
  EXPECT_THROW(computeSpecificInformations(c.h, fresh), std::invalid_argument);
  JointHistogram empty = histogramOf(2, 3, { 0, 0, 0, 0, 0, 0 });
  EXPECT_THROW(computeSpecificInformations(empty, c.m), std::invalid_argument);
  JointHistogram malformed = histogramOf(2, 3, { 1, 2, 3 });
  EXPECT_THROW(computeSpecificInformations(malformed, c.m), std::invalid_argument);
  // Without computeSpecificInformations the tables are empty and mapping them is refused.
  std::vector<float> out(8);
  EXPECT_THROW(
    mapSpecificInformationsToVoxels(c.qa, c.qb, c.m, out.data(), nullptr, nullptr, nullptr),
    std::invalid_argument);
  computeSpecificInformations(c.h, c.m);
  EXPECT_NO_THROW(
    mapSpecificInformationsToVoxels(c.qa, c.qb, c.m, out.data(), nullptr, nullptr, nullptr));
  // Tables of another bin count than the histogram's are refused.
  JointHistogram wider = histogramOf(3, 3, { 1, 0, 0, 0, 1, 0, 0, 0, 1 });
  EXPECT_THROW(computeSpecificInformations(wider, c.m), std::invalid_argument);
}

TEST(ChannelMeasures, SpecificInformationIdentitiesOnRandomHistograms)
{
  // sum_x p(x) I_k(x) = I(A;B) for k = 1, 2, 3, both directions (SPEC 11), on random
  // joint histograms: sparse and dense, square or not, with empty rows and columns.
  std::mt19937_64 rng(17);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial)
  {
    std::uniform_int_distribution<int> size(1, trial < 40 ? 40 : 300);
    const int na = size(rng);
    const int nb = size(rng);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double density = trial % 3 == 0 ? 0.05 : trial % 3 == 1 ? 0.5 : 1.0;
    const uint64_t scale = trial % 2 ? 1000000000ull : 20ull;
    std::vector<uint64_t> counts(static_cast<size_t>(na) * nb, 0);
    for (auto& n : counts)
    {
      if (u(rng) < density)
      {
        n = 1 + static_cast<uint64_t>(u(rng) * static_cast<double>(scale));
      }
    }
    counts[static_cast<size_t>(rng() % counts.size())] += 1; // never empty
    const JointHistogram h = histogramOf(na, nb, counts);
    const ChannelMeasures m = measuresOf(h);
    SCOPED_TRACE(
      "trial " + std::to_string(trial) + ": " + std::to_string(na) + " x " + std::to_string(nb));
    const double mi = m.mutualInformation;
    EXPECT_NEAR(average(m.probabilityA, m.mutualInformationPerBinA), mi, 1e-9);
    EXPECT_NEAR(average(m.probabilityB, m.mutualInformationPerBinB), mi, 1e-9);
    expectSpecificInformationIdentities(m, 1e-9);
    // Against the definitions, bin by bin, from the probabilities.
    const double total = static_cast<double>(h.total);
    checked += expectSpecificInformationDefinitions(
      sideA(m), sideB(m), [&](int i, int j) { return h.at(i, j); }, total);
    expectSpecificInformationDefinitions(
      sideB(m), sideA(m), [&](int j, int i) { return h.at(i, j); }, total);
  }
  EXPECT_GT(checked, 1000);
}

TEST(ChannelMeasures, SpecificInformationIdentitiesOnRandomData)
{
  // The same identities on histograms of correlated random volumes, with the maps:
  // the voxel mean of each map is I(A;B) too.
  std::vector<float> a, b;
  correlatedPair(
    5, [](float x, float noise) { return 0.6f * x + 0.2f * x * x + 0.4f * noise; }, a, b);
  for (int bins : { 2, 17, 256 })
  {
    const QuantizedModel qa = quantized(a, bins);
    const QuantizedModel qb = quantized(b, bins);
    JointHistogram h;
    computeJointHistogram(qa, qb, h);
    const ChannelMeasures m = measuresOf(h);
    SCOPED_TRACE(std::to_string(bins) + " bins");
    expectSpecificInformationIdentities(m, 1e-9);
    std::vector<float> maps[4];
    for (auto& x : maps)
    {
      x.resize(a.size());
    }
    mapSpecificInformationsToVoxels(
      qa, qb, m, maps[0].data(), maps[1].data(), maps[2].data(), maps[3].data());
    for (int k = 0; k < 4; ++k)
    {
      double sum = 0.0;
      for (float x : maps[k])
      {
        sum += x;
      }
      EXPECT_NEAR(sum / static_cast<double>(a.size()), m.mutualInformation, 1e-5) << k;
    }
    EXPECT_GT(m.mutualInformation, bins == 2 ? 0.001 : 0.1);
  }
}

TEST(ChannelMeasures, SpecificInformationMapsDoNotDependOnThreads)
{
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const size_t n = 300001;
  std::vector<float> a(n), b(n);
  for (size_t v = 0; v < n; ++v)
  {
    a[v] = u(rng) < 0.01f ? kNaNf : u(rng);
    b[v] = u(rng) < 0.01f ? kNaNf : a[v] * u(rng);
  }
  const QuantizedModel qa = quantized(a, 64);
  const QuantizedModel qb = quantized(b, 64);
  JointHistogram h;
  computeJointHistogram(qa, qb, h);
  const ChannelMeasures m = measuresOf(h);
  std::vector<float> one[4], two[4];
  for (int threads : { 1, 3 })
  {
    setThreadCount(threads);
    auto& out = threads == 1 ? one : two;
    for (auto& x : out)
    {
      x.assign(n, 0.0f);
    }
    mapSpecificInformationsToVoxels(
      qa, qb, m, out[0].data(), out[1].data(), out[2].data(), out[3].data());
  }
  setThreadCount(0);
  for (int k = 0; k < 4; ++k)
  {
    EXPECT_EQ(std::memcmp(one[k].data(), two[k].data(), n * sizeof(float)), 0) << k;
  }
}

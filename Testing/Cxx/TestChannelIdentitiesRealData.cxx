// SPDX-License-Identifier: BSD-3-Clause
// SPEC section 3 identities (and SPEC 11's for the specific informations) on real volumes
// (../shared/data, see its README.md), and bit-identical results for 1 and 2 threads. Reads NIfTI
// through ITK in the test only.
#include "ChannelMeasures.h"
#include "FusionRules.h"
#include "JointHistogram.h"
#include "Normalization.h"
#include "ParallelFor.h"
#include "Quantization.h"

#include "ChannelIdentities.h"
#include "RealDataVolume.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <string>
#include <vector>

using namespace infofusion;

namespace
{

using Volume = RealDataVolume;

const Volume& load(const std::string& name)
{
  return loadRealData(name);
}

struct Pair
{
  QuantizedModel a, b;
  JointHistogram joint;
  ChannelMeasures measures;
};

Pair measure(const Volume& va, const Volume& vb, int bins)
{
  Pair p;
  const int64_t n = static_cast<int64_t>(va.values.size());
  quantize(va.values.data(), nullptr, n, bins, p.a);
  quantize(vb.values.data(), nullptr, n, bins, p.b);
  computeJointHistogram(p.a, p.b, p.joint);
  computeChannelMeasures(p.joint, p.measures);
  computeSpecificInformations(p.joint, p.measures);
  return p;
}

void checkIdentities(const std::string& nameA, const std::string& nameB)
{
  const Volume& va = load(nameA);
  const Volume& vb = load(nameB);
  ASSERT_GT(va.values.size(), 100000u);
  ASSERT_TRUE(va.shape.nx == vb.shape.nx && va.shape.ny == vb.shape.ny &&
    va.shape.nz == vb.shape.nz)
    << nameA << " and " << nameB << " share a grid";
  for (int bins : { 2, 256, 4096 })
  {
    SCOPED_TRACE(nameA + " / " + nameB + ", " + std::to_string(bins) + " bins");
    const Pair p = measure(va, vb, bins);
    const ChannelMeasures& m = p.measures;
    EXPECT_EQ(p.joint.total, static_cast<uint64_t>(std::min(p.a.validCount, p.b.validCount)));
    double sumPA = 0, sumPB = 0;
    double minCe = 0, minMi = 0;
    int usedA = 0;
    for (int i = 0; i < bins; ++i)
    {
      sumPA += m.probabilityA[i];
      sumPB += m.probabilityB[i];
      if (m.probabilityA[i] > 0)
      {
        ++usedA;
        minCe = std::min(minCe, m.conditionalEntropyPerBinA[i]);
        minMi = std::min(minMi, m.mutualInformationPerBinA[i]);
      }
      else
      {
        EXPECT_TRUE(std::isnan(m.conditionalEntropyPerBinA[i]));
      }
      if (m.probabilityB[i] > 0)
      {
        minCe = std::min(minCe, m.conditionalEntropyPerBinB[i]);
        minMi = std::min(minMi, m.mutualInformationPerBinB[i]);
      }
    }
    EXPECT_NEAR(sumPA, 1.0, 1e-12);
    EXPECT_NEAR(sumPB, 1.0, 1e-12);
    // SPEC section 3.
    channel_identities::expectChannelIdentities(m, 1e-9);
    // Bounds.
    EXPECT_GE(minCe, -1e-12);
    EXPECT_GE(minMi, -1e-12);
    EXPECT_GT(m.mutualInformation, 0.0);
    EXPECT_LE(m.mutualInformation, std::min(m.entropyA, m.entropyB) + 1e-12);
    EXPECT_LE(m.entropyA, std::log2(static_cast<double>(bins)) + 1e-12);
    EXPECT_GE(m.jointEntropy, std::max(m.entropyA, m.entropyB) - 1e-12);
    EXPECT_GT(usedA, 1);
    // SPEC 11: sum_x p(x) I_k(x) = I(A;B) for k = 1 (MI above), 2 and 3, both directions;
    // I2_A(i) = H(B) - CE_A(i); I2 and I3 NaN on the empty bins.
    channel_identities::expectSpecificInformationIdentities(m, 1e-9);
    for (int i = 0; i < bins; ++i)
    {
      if (m.probabilityA[i] > 0)
      {
        EXPECT_NEAR(
          m.specificInformation2PerBinA[i], m.entropyB - m.conditionalEntropyPerBinA[i], 1e-12);
      }
      else
      {
        EXPECT_TRUE(std::isnan(m.specificInformation2PerBinA[i]));
        EXPECT_TRUE(std::isnan(m.specificInformation3PerBinA[i]));
      }
      if (m.probabilityB[i] == 0)
      {
        EXPECT_TRUE(std::isnan(m.specificInformation2PerBinB[i]));
        EXPECT_TRUE(std::isnan(m.specificInformation3PerBinB[i]));
      }
    }
  }
}

} // namespace

TEST(ChannelIdentitiesRealData, StrokeT1WithFlair)
{
  INFOFUSION_REQUIRE_REAL_DATA("stroke_T1.nii.gz", "stroke_FLAIR.nii.gz");
  checkIdentities("stroke_T1.nii.gz", "stroke_FLAIR.nii.gz");
}

TEST(ChannelIdentitiesRealData, SpmT1WithPet)
{
  INFOFUSION_REQUIRE_REAL_DATA("spm_avg152T1.nii.gz", "spm_PET.nii.gz");
  checkIdentities("spm_avg152T1.nii.gz", "spm_PET.nii.gz");
}

TEST(ChannelIdentitiesRealData, MapsFollowTheTables)
{
  INFOFUSION_REQUIRE_REAL_DATA("stroke_T1.nii.gz", "stroke_FLAIR.nii.gz");
  const Volume& va = load("stroke_T1.nii.gz");
  const Volume& vb = load("stroke_FLAIR.nii.gz");
  const Pair p = measure(va, vb, 256);
  const size_t n = va.values.size();
  std::vector<float> ceA(n), ceB(n), miA(n), miB(n), i2A(n), i2B(n), i3A(n), i3B(n);
  mapChannelMeasuresToVoxels(p.a, p.b, p.measures, ceA.data(), ceB.data(), miA.data(), miB.data());
  mapSpecificInformationsToVoxels(
    p.a, p.b, p.measures, i2A.data(), i2B.data(), i3A.data(), i3B.data());
  // Voxel by voxel, against the bins worked out here from the SPEC formula.
  const double loA = *std::min_element(va.values.begin(), va.values.end());
  const double hiA = *std::max_element(va.values.begin(), va.values.end());
  int wrong = 0;
  for (size_t v = 0; v < n; v += 97)
  {
    const int binA =
      std::min(255, static_cast<int>(std::floor((va.values[v] - loA) / (hiA - loA) * 256)));
    wrong += p.a.bins[v] != binA;
    wrong += ceA[v] != static_cast<float>(p.measures.conditionalEntropyPerBinA[binA]);
    wrong += miA[v] != static_cast<float>(p.measures.mutualInformationPerBinA[binA]);
    wrong += ceB[v] != static_cast<float>(p.measures.conditionalEntropyPerBinB[p.b.bins[v]]);
    wrong += miB[v] != static_cast<float>(p.measures.mutualInformationPerBinB[p.b.bins[v]]);
    wrong += i2A[v] != static_cast<float>(p.measures.specificInformation2PerBinA[binA]);
    wrong += i3A[v] != static_cast<float>(p.measures.specificInformation3PerBinA[binA]);
    wrong += i2B[v] != static_cast<float>(p.measures.specificInformation2PerBinB[p.b.bins[v]]);
    wrong += i3B[v] != static_cast<float>(p.measures.specificInformation3PerBinB[p.b.bins[v]]);
  }
  EXPECT_EQ(wrong, 0);
  // The voxel mean of every I_k map is I(A;B) (every voxel of the pair is valid in both).
  for (const auto* map : { &miA, &miB, &i2A, &i2B, &i3A, &i3B })
  {
    double sum = 0.0;
    for (float x : *map)
    {
      sum += x;
    }
    EXPECT_NEAR(sum / static_cast<double>(n), p.measures.mutualInformation, 1e-5);
  }
  // I2 is negative somewhere on this pair (more uncertainty about B than on average).
  EXPECT_LT(*std::min_element(i2A.begin(), i2A.end()), 0.0f);
}

namespace
{
struct Everything
{
  QuantizedModel a, b;
  JointHistogram joint;
  ChannelMeasures measures;
  std::vector<float> ceA, ceB, miA, miB, i2A, i2B, i3A, i3B, singleCeA, nceA, nceB, fused;
  std::vector<uint8_t> source, redGreen;
};

Everything runAll(const Volume& va, const Volume& vb, int threads)
{
  setThreadCount(threads);
  Everything e;
  const int64_t n = static_cast<int64_t>(va.values.size());
  quantize(va.values.data(), nullptr, n, 256, e.a);
  quantize(vb.values.data(), nullptr, n, 256, e.b);
  computeJointHistogram(e.a, e.b, e.joint);
  computeChannelMeasures(e.joint, e.measures);
  computeSpecificInformations(e.joint, e.measures);
  for (auto* m : { &e.ceA,
         &e.ceB,
         &e.miA,
         &e.miB,
         &e.i2A,
         &e.i2B,
         &e.i3A,
         &e.i3B,
         &e.singleCeA,
         &e.nceA,
         &e.nceB,
         &e.fused })
  {
    m->resize(n);
  }
  mapChannelMeasuresToVoxels(
    e.a, e.b, e.measures, e.ceA.data(), e.ceB.data(), e.miA.data(), e.miB.data());
  mapSpecificInformationsToVoxels(
    e.a, e.b, e.measures, e.i2A.data(), e.i2B.data(), e.i3A.data(), e.i3B.data());
  mapPerBinToVoxels(e.a, e.b, e.measures.conditionalEntropyPerBinA, e.singleCeA.data());
  normalizeAndCollapse(e.ceA.data(), n, 10, 5, e.nceA.data());
  normalizeAndCollapse(e.ceB.data(), n, 0, 20, e.nceB.data());
  FusionParameters params;
  params.strategy = FusionStrategy::NMCE;
  e.source.resize(n);
  decideSource(params, e.nceA.data(), e.nceB.data(), e.a, e.b, e.source.data());
  e.redGreen.resize(3 * n);
  composeFused(va.values.data(),
    vb.values.data(),
    e.a,
    e.b,
    e.source.data(),
    n,
    e.fused.data(),
    e.redGreen.data());
  setThreadCount(0);
  return e;
}

template <typename T>
bool sameBits(const std::vector<T>& x, const std::vector<T>& y)
{
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(T)) == 0;
}
} // namespace

TEST(ChannelIdentitiesRealData, BitIdenticalForOneAndTwoThreads)
{
  INFOFUSION_REQUIRE_REAL_DATA("stroke_T1.nii.gz", "stroke_FLAIR.nii.gz");
  const Volume& va = load("stroke_T1.nii.gz");
  const Volume& vb = load("stroke_FLAIR.nii.gz");
  const Everything one = runAll(va, vb, 1);
  const Everything two = runAll(va, vb, 2);
  EXPECT_EQ(one.a.bins, two.a.bins);
  EXPECT_EQ(one.b.bins, two.b.bins);
  EXPECT_EQ(one.joint.counts, two.joint.counts);
  EXPECT_TRUE(
    sameBits(one.measures.conditionalEntropyPerBinA, two.measures.conditionalEntropyPerBinA));
  EXPECT_TRUE(
    sameBits(one.measures.conditionalEntropyPerBinB, two.measures.conditionalEntropyPerBinB));
  EXPECT_TRUE(
    sameBits(one.measures.mutualInformationPerBinA, two.measures.mutualInformationPerBinA));
  EXPECT_TRUE(
    sameBits(one.measures.mutualInformationPerBinB, two.measures.mutualInformationPerBinB));
  EXPECT_EQ(one.measures.mutualInformation, two.measures.mutualInformation);
  EXPECT_EQ(one.measures.jointEntropy, two.measures.jointEntropy);
  EXPECT_TRUE(sameBits(one.ceA, two.ceA));
  EXPECT_TRUE(sameBits(one.ceB, two.ceB));
  EXPECT_TRUE(sameBits(one.miA, two.miA));
  EXPECT_TRUE(sameBits(one.miB, two.miB));
  EXPECT_TRUE(
    sameBits(one.measures.specificInformation3PerBinA, two.measures.specificInformation3PerBinA));
  EXPECT_TRUE(
    sameBits(one.measures.specificInformation3PerBinB, two.measures.specificInformation3PerBinB));
  EXPECT_TRUE(sameBits(one.i2A, two.i2A));
  EXPECT_TRUE(sameBits(one.i2B, two.i2B));
  EXPECT_TRUE(sameBits(one.i3A, two.i3A));
  EXPECT_TRUE(sameBits(one.i3B, two.i3B));
  EXPECT_TRUE(sameBits(one.singleCeA, one.ceA)); // the single map equals the four-in-one pass
  EXPECT_TRUE(sameBits(one.nceA, two.nceA));
  EXPECT_TRUE(sameBits(one.nceB, two.nceB));
  EXPECT_TRUE(sameBits(one.source, two.source));
  EXPECT_TRUE(sameBits(one.fused, two.fused));
  EXPECT_TRUE(sameBits(one.redGreen, two.redGreen));
  // The fusion took something from each model.
  const int64_t fromB = std::count(one.source.begin(), one.source.end(), uint8_t(1));
  EXPECT_GT(fromB, 0);
  EXPECT_LT(fromB, static_cast<int64_t>(one.source.size()));
}

namespace
{
/// Seconds of the SPEC section 3 pipeline: quantize both, joint histogram, per-bin
/// tables, the four maps. Best of `repeats`.
template <typename T>
double timePipeline(const std::vector<T>& a, const std::vector<T>& b, int threads, int repeats)
{
  setThreadCount(threads);
  const int64_t n = static_cast<int64_t>(a.size());
  QuantizedModel qa, qb;
  JointHistogram joint;
  ChannelMeasures m;
  std::vector<float> ceA(n), ceB(n), miA(n), miB(n);
  double best = 1e9;
  for (int r = 0; r < repeats; ++r)
  {
    const auto t0 = std::chrono::steady_clock::now();
    quantize(a.data(), nullptr, n, 256, qa);
    quantize(b.data(), nullptr, n, 256, qb);
    computeJointHistogram(qa, qb, joint);
    computeChannelMeasures(joint, m);
    mapChannelMeasuresToVoxels(qa, qb, m, ceA.data(), ceB.data(), miA.data(), miB.data());
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
  }
  setThreadCount(0);
  return best;
}
} // namespace

TEST(ChannelIdentitiesRealData, TimingReport)
{
  INFOFUSION_REQUIRE_REAL_DATA("stroke_T1.nii.gz", "stroke_FLAIR.nii.gz");
  // Prints, does not assert a time: the machine is shared.
  const Volume& va = load("stroke_T1.nii.gz");
  const Volume& vb = load("stroke_FLAIR.nii.gz");
  std::vector<uint8_t> ua(va.values.size()), ub(vb.values.size());
  bool integral = true;
  for (size_t v = 0; v < ua.size(); ++v)
  {
    ua[v] = static_cast<uint8_t>(va.values[v]);
    ub[v] = static_cast<uint8_t>(vb.values[v]);
    integral = integral && ua[v] == va.values[v] && ub[v] == vb.values[v];
  }
  EXPECT_TRUE(integral) << "stroke T1 and FLAIR are uint8 volumes";
  for (int threads : { 1, 2 })
  {
    const double tf = timePipeline(va.values, vb.values, threads, 7);
    const double tu = timePipeline(ua, ub, threads, 7);
    std::cout << "[ timing ] stroke T1/FLAIR " << va.values.size()
              << " voxels, 256 bins, quantize x2 + joint histogram + tables + 4 maps, " << threads
              << " thread(s): float input " << tf * 1e3 << " ms, uint8 input " << tu * 1e3 << " ms"
              << std::endl;
    EXPECT_GT(tf, 0.0);
  }
}

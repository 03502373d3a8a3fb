// SPDX-License-Identifier: BSD-3-Clause
// The multimodal head phantom (SPEC section 9): its tissues, their contrast in each
// modality, and its determinism.
#include "HeadPhantom.h"
#include "ParallelFor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace infofusion;

namespace
{

HeadPhantomParameters smallGrid()
{
  HeadPhantomParameters p;
  p.nx = 64;
  p.ny = 64;
  p.nz = 48;
  return p;
}

std::array<int64_t, kHeadTissueCount> countLabels(const HeadPhantom& phantom)
{
  std::array<int64_t, kHeadTissueCount> counts{};
  for (uint8_t l : phantom.label)
  {
    ++counts.at(l);
  }
  return counts;
}

QualityTissue groupOf(int label)
{
  QualityTissue group;
  if (!qualityTissueOf(static_cast<HeadTissue>(label), group))
  {
    throw std::logic_error("background has no quality tissue");
  }
  return group;
}

// How well one modality tells a tissue apart by intensity alone. Inside the head (the
// background air is never in question), each voxel goes to the label whose mean
// intensity is nearest to its own; a voxel is identified when that label belongs to its
// own quality tissue (grey and white matter are both parenchyma, scalp and fat both soft
// tissue). Measured on voxels free of partial volume, so the number is the tissues'
// contrast against the noise and not the grid's resolution of thin layers.
struct Separation
{
  std::array<double, kQualityTissueCount> identified{}; // fraction of the tissue's voxels
  std::array<double, kQualityTissueCount> dPrime{};     // worst pair against other tissues
  std::array<double, kHeadTissueCount> labelIdentified{};
  std::array<int64_t, kQualityTissueCount> voxels{};
};

Separation measureSeparation(const HeadPhantom& phantom,
  const std::vector<float>& image,
  bool pureOnly = true)
{
  const size_t n = image.size();
  std::array<double, kHeadTissueCount> sum{}, sum2{};
  std::array<int64_t, kHeadTissueCount> count{};
  for (size_t v = 0; v < n; ++v)
  {
    if (phantom.labelFraction[v] == 1.0f)
    {
      const int l = phantom.label[v];
      sum[l] += image[v];
      sum2[l] += double(image[v]) * image[v];
      ++count[l];
    }
  }
  std::array<double, kHeadTissueCount> mean{}, sd{};
  for (int l = 1; l < kHeadTissueCount; ++l)
  {
    EXPECT_GT(count[l], 0) << headTissueName(static_cast<HeadTissue>(l));
    mean[l] = sum[l] / double(std::max<int64_t>(1, count[l]));
    sd[l] = std::sqrt(
      std::max(0.0, sum2[l] / double(std::max<int64_t>(1, count[l])) - mean[l] * mean[l]));
  }
  std::array<int64_t, kQualityTissueCount> hits{}, total{};
  std::array<int64_t, kHeadTissueCount> labelHits{}, labelTotal{};
  for (size_t v = 0; v < n; ++v)
  {
    const int l = phantom.label[v];
    if (l == 0 || (pureOnly && phantom.labelFraction[v] != 1.0f))
    {
      continue;
    }
    int nearest = 1;
    for (int c = 2; c < kHeadTissueCount; ++c)
    {
      if (std::abs(image[v] - mean[c]) < std::abs(image[v] - mean[nearest]))
      {
        nearest = c;
      }
    }
    const auto g = static_cast<size_t>(groupOf(l));
    const bool hit = groupOf(nearest) == groupOf(l);
    hits[g] += hit;
    ++total[g];
    labelHits[l] += hit;
    ++labelTotal[l];
  }
  Separation out;
  for (int g = 0; g < kQualityTissueCount; ++g)
  {
    out.identified[g] = total[g] ? double(hits[g]) / double(total[g]) : 0.0;
    out.voxels[g] = total[g];
    out.dPrime[g] = std::numeric_limits<double>::infinity();
  }
  for (int l = 1; l < kHeadTissueCount; ++l)
  {
    out.labelIdentified[l] = labelTotal[l] ? double(labelHits[l]) / double(labelTotal[l]) : 0.0;
    for (int u = 1; u < kHeadTissueCount; ++u)
    {
      if (groupOf(u) != groupOf(l))
      {
        const double d =
          std::abs(mean[l] - mean[u]) / std::sqrt(0.5 * (sd[l] * sd[l] + sd[u] * sd[u]));
        auto& slot = out.dPrime[static_cast<size_t>(groupOf(l))];
        slot = std::min(slot, d);
      }
    }
  }
  return out;
}

// The smallest literature contrast between a label and any label of another quality
// tissue, in noise standard deviations: what the table promises before any voxel is made.
double tableContrastToNoise(int label, bool ct, double noise)
{
  double smallest = std::numeric_limits<double>::infinity();
  for (int u = 1; u < kHeadTissueCount; ++u)
  {
    if (groupOf(u) != groupOf(label))
    {
      const TissueIntensity a = headTissueIntensity(static_cast<HeadTissue>(label));
      const TissueIntensity b = headTissueIntensity(static_cast<HeadTissue>(u));
      smallest = std::min(smallest, std::abs(ct ? a.ct - b.ct : a.mr - b.mr) / noise);
    }
  }
  return smallest;
}

} // namespace

TEST(HeadPhantom, NamesTheTissuesAndTheirModalities)
{
  EXPECT_STREQ(headTissueName(HeadTissue::Background), "Background");
  EXPECT_STREQ(headTissueName(HeadTissue::Lesion), "Lesion");
  EXPECT_STREQ(qualityTissueName(QualityTissue::SoftTissue), "soft tissue");
  QualityTissue q;
  EXPECT_FALSE(qualityTissueOf(HeadTissue::Background, q));
  EXPECT_EQ(expectedModality(HeadTissue::Background), Modality::None);
  for (auto t : { HeadTissue::GreyMatter,
         HeadTissue::WhiteMatter,
         HeadTissue::Ventricles,
         HeadTissue::Scalp,
         HeadTissue::Fat,
         HeadTissue::Lesion })
  {
    EXPECT_EQ(expectedModality(t), Modality::MR) << headTissueName(t);
  }
  for (auto t : { HeadTissue::Bone, HeadTissue::Sinus })
  {
    EXPECT_EQ(expectedModality(t), Modality::CT) << headTissueName(t);
  }
  ASSERT_TRUE(qualityTissueOf(HeadTissue::Fat, q));
  EXPECT_EQ(q, QualityTissue::SoftTissue);
  ASSERT_TRUE(qualityTissueOf(HeadTissue::WhiteMatter, q));
  EXPECT_EQ(q, QualityTissue::Parenchyma);
}

TEST(HeadPhantom, TissueTableFollowsTheLiterature)
{
  // The ranges cited in HeadPhantom.cxx; a change of the table has to change these too.
  auto ct = [](HeadTissue t) { return headTissueIntensity(t).ct; };
  auto mr = [](HeadTissue t) { return headTissueIntensity(t).mr; };
  EXPECT_EQ(ct(HeadTissue::Background), -1000.0);
  EXPECT_EQ(ct(HeadTissue::Sinus), -1000.0);
  EXPECT_NEAR(ct(HeadTissue::Fat), -100.0, 50.0);
  EXPECT_NEAR(ct(HeadTissue::Ventricles), 7.5, 7.5);
  EXPECT_NEAR(ct(HeadTissue::WhiteMatter), 25.0, 5.0);
  EXPECT_NEAR(ct(HeadTissue::GreyMatter), 40.0, 5.0);
  EXPECT_NEAR(ct(HeadTissue::Scalp), 50.0, 10.0);
  EXPECT_NEAR(ct(HeadTissue::Bone), 1100.0, 400.0);
  EXPECT_LT(std::abs(ct(HeadTissue::Lesion) - ct(HeadTissue::GreyMatter)), 10.0);
  EXPECT_EQ(mr(HeadTissue::Fat), 1.0);
  EXPECT_GT(mr(HeadTissue::WhiteMatter), mr(HeadTissue::GreyMatter));
  EXPECT_GT(mr(HeadTissue::GreyMatter), mr(HeadTissue::Lesion));
  EXPECT_GT(mr(HeadTissue::Lesion), mr(HeadTissue::Ventricles));
  EXPECT_LE(mr(HeadTissue::Bone), 0.05);
  EXPECT_LE(mr(HeadTissue::Sinus), 0.05);
  EXPECT_LE(mr(HeadTissue::Background), 0.05);
}

TEST(HeadPhantom, EveryQualityTissueIsPresentAtTheDefaultSize)
{
  const HeadPhantom phantom = makeHeadPhantom(HeadPhantomParameters{});
  ASSERT_EQ(phantom.label.size(), size_t(128 * 128 * 96));
  const auto counts = countLabels(phantom);
  for (int l = 0; l < kHeadTissueCount; ++l)
  {
    std::cout << std::setw(12) << headTissueName(static_cast<HeadTissue>(l)) << std::setw(9)
              << counts[l] << " voxels\n";
  }
  // Floors at about half of each structure's ellipsoid volume on this grid (voxel
  // volume (2/127)^2 (2/95) in normalized units): Gach's six lesions hold ~370 voxels,
  // the three sinuses ~830, the clipped orbits ~1200.
  EXPECT_GT(counts[size_t(HeadTissue::Lesion)], 180);
  EXPECT_GT(counts[size_t(HeadTissue::Sinus)], 400);
  EXPECT_GT(counts[size_t(HeadTissue::Fat)], 600);
  EXPECT_GT(counts[size_t(HeadTissue::Ventricles)], 10000);
  EXPECT_GT(counts[size_t(HeadTissue::WhiteMatter)], 7000);
  EXPECT_GT(counts[size_t(HeadTissue::GreyMatter)], 150000);
  EXPECT_GT(counts[size_t(HeadTissue::Bone)], 30000);
  EXPECT_GT(counts[size_t(HeadTissue::Scalp)], 25000);
  // The head fills about a third of the grid, and stays inside it.
  const double head = 1.0 - double(counts[0]) / double(phantom.label.size());
  EXPECT_GT(head, 0.25);
  EXPECT_LT(head, 0.45);
  for (int64_t k = 0; k < phantom.shape.nz; ++k)
  {
    for (int64_t j = 0; j < phantom.shape.ny; ++j)
    {
      for (int64_t i = 0; i < phantom.shape.nx; ++i)
      {
        if (i == 0 || j == 0 || k == 0 || i == phantom.shape.nx - 1 || j == phantom.shape.ny - 1 ||
          k == phantom.shape.nz - 1)
        {
          ASSERT_EQ(phantom.label[phantom.shape.index(i, j, k)], 0);
        }
      }
    }
  }
}

// SPEC section 9's premise: each tissue is told apart in its expected modality, and
// poorly in the other. Thresholds: the expected modality reaches the table's "++"
// (0.9). Where the literature values put a tissue within 2 noise standard deviations of
// another tissue in the other modality, a nearest-mean rule can identify at most
// Phi(1) = 0.84 of it, so there it must stay under "++". Otherwise (CSF is ~3 sd below
// white matter in CT, fat ~18 sd below CSF) it only has to do worse than the expected
// modality.
TEST(HeadPhantom, EachTissueIsDistinguishedInItsExpectedModality)
{
  const HeadPhantomParameters parameters;
  const HeadPhantom phantom = makeHeadPhantom(parameters);
  const Separation ct = measureSeparation(phantom, phantom.ct);
  const Separation mr = measureSeparation(phantom, phantom.mr);
  const Separation ctAll = measureSeparation(phantom, phantom.ct, false);
  const Separation mrAll = measureSeparation(phantom, phantom.mr, false);
  std::cout << std::fixed << std::setprecision(3)
            << "tissue        expected  voxels   CT-id   MR-id  CT-d'  MR-d'  (all voxels: CT-id "
               "MR-id)\n";
  for (int g = 0; g < kQualityTissueCount; ++g)
  {
    const auto tissue = static_cast<QualityTissue>(g);
    const bool expectCT = expectedModality(tissue) == Modality::CT;
    std::cout << std::setw(12) << qualityTissueName(tissue) << std::setw(8)
              << (expectCT ? "CT" : "MR") << std::setw(9) << ct.voxels[g] << std::setw(8)
              << ct.identified[g] << std::setw(8) << mr.identified[g] << std::setw(7)
              << std::setprecision(2) << ct.dPrime[g] << std::setw(7) << mr.dPrime[g]
              << std::setprecision(3) << "   " << ctAll.identified[g] << " " << mrAll.identified[g]
              << "\n";
    const Separation& expected = expectCT ? ct : mr;
    const Separation& other = expectCT ? mr : ct;
    EXPECT_GE(expected.identified[g], 0.9) << qualityTissueName(tissue);
    EXPECT_GT(expected.identified[g], other.identified[g] + 0.05) << qualityTissueName(tissue);
    EXPECT_GT(expected.dPrime[g], other.dPrime[g]) << qualityTissueName(tissue);
  }
  for (int l = 1; l < kHeadTissueCount; ++l)
  {
    const auto tissue = static_cast<HeadTissue>(l);
    const bool otherIsCT = expectedModality(tissue) == Modality::MR;
    const double contrast =
      tableContrastToNoise(l, otherIsCT, otherIsCT ? parameters.ctNoise : parameters.mrNoise);
    const double identified = (otherIsCT ? ct : mr).labelIdentified[l];
    std::cout << std::setw(12) << headTissueName(tissue) << ": in " << (otherIsCT ? "CT" : "MR")
              << " (not expected) table contrast " << std::setprecision(2) << contrast
              << " sd, identified " << std::setprecision(3) << identified << "\n";
    if (contrast < 2.0)
    {
      EXPECT_LT(identified, 0.9) << headTissueName(tissue);
    }
  }
}

TEST(HeadPhantom, IsIdenticalForAnyThreadCount)
{
  const HeadPhantomParameters parameters = smallGrid();
  setThreadCount(1);
  const HeadPhantom reference = makeHeadPhantom(parameters);
  for (int threads : { 2, 3, 7 })
  {
    setThreadCount(threads);
    const HeadPhantom other = makeHeadPhantom(parameters);
    EXPECT_EQ(other.label, reference.label) << threads;
    EXPECT_EQ(0, std::memcmp(other.ct.data(), reference.ct.data(), reference.ct.size() * 4))
      << threads;
    EXPECT_EQ(0, std::memcmp(other.mr.data(), reference.mr.data(), reference.mr.size() * 4))
      << threads;
    EXPECT_EQ(other.labelFraction, reference.labelFraction) << threads;
  }
  setThreadCount(0);
}

TEST(HeadPhantom, TheSeedChangesTheNoiseAndNothingElse)
{
  HeadPhantomParameters parameters = smallGrid();
  const HeadPhantom first = makeHeadPhantom(parameters);
  const HeadPhantom again = makeHeadPhantom(parameters);
  EXPECT_EQ(0, std::memcmp(first.ct.data(), again.ct.data(), first.ct.size() * 4));
  EXPECT_EQ(0, std::memcmp(first.mr.data(), again.mr.data(), first.mr.size() * 4));
  parameters.seed = 2;
  const HeadPhantom second = makeHeadPhantom(parameters);
  EXPECT_EQ(second.label, first.label);
  int64_t ctDiffers = 0;
  int64_t mrDiffers = 0;
  for (size_t v = 0; v < first.ct.size(); ++v)
  {
    ctDiffers += first.ct[v] != second.ct[v];
    mrDiffers += first.mr[v] != second.mr[v];
  }
  // Every voxel but the few clamped at -1024 HU in both.
  EXPECT_GT(ctDiffers, int64_t(first.ct.size() * 0.99));
  EXPECT_GT(mrDiffers, int64_t(first.mr.size() * 0.99));
  EXPECT_EQ(hashedNormal(1, 12345), hashedNormal(1, 12345));
  EXPECT_NE(hashedNormal(1, 12345), hashedNormal(2, 12345));
  EXPECT_NE(hashedNormal(1, 12345), hashedNormal(1, 12346));
}

TEST(HeadPhantom, NoiseHasTheRequestedSpread)
{
  // The hashed deviates are standard normal.
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i)
  {
    const double z = hashedNormal(7, uint64_t(i));
    sum += z;
    sum2 += z * z;
    sum4 += z * z * z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NEAR(sum4 / n, 3.0, 0.06);

  // In pure grey matter: CT sd = CTNoise; MR, at an SNR of 30, is Gaussian to within a
  // fraction of a percent.
  HeadPhantomParameters parameters = smallGrid();
  parameters.ctNoise = 8.0;
  parameters.mrNoise = 0.02;
  const HeadPhantom phantom = makeHeadPhantom(parameters);
  double ctSum = 0, ctSum2 = 0, mrSum = 0, mrSum2 = 0;
  int64_t count = 0;
  for (size_t v = 0; v < phantom.ct.size(); ++v)
  {
    if (phantom.label[v] == uint8_t(HeadTissue::GreyMatter) && phantom.labelFraction[v] == 1.0f)
    {
      ctSum += phantom.ct[v];
      ctSum2 += double(phantom.ct[v]) * phantom.ct[v];
      mrSum += phantom.mr[v];
      mrSum2 += double(phantom.mr[v]) * phantom.mr[v];
      ++count;
    }
  }
  ASSERT_GT(count, 10000);
  const double ctMean = ctSum / count;
  const double mrMean = mrSum / count;
  EXPECT_NEAR(ctMean, 40.0, 0.3);
  EXPECT_NEAR(std::sqrt(ctSum2 / count - ctMean * ctMean), 8.0, 0.2);
  EXPECT_NEAR(mrMean, 0.6, 0.002);
  EXPECT_NEAR(std::sqrt(mrSum2 / count - mrMean * mrMean), 0.02, 0.001);
}

TEST(HeadPhantom, CTStaysInTheScannerRange)
{
  HeadPhantomParameters parameters = smallGrid();
  parameters.ctNoise = 100.0; // pushes air under -1024 and nothing over 3071
  const HeadPhantom phantom = makeHeadPhantom(parameters);
  const auto range = std::minmax_element(phantom.ct.begin(), phantom.ct.end());
  EXPECT_EQ(*range.first, float(kMinHounsfield));
  EXPECT_LE(*range.second, float(kMaxHounsfield));
  for (float v : makeHeadPhantom(smallGrid()).ct)
  {
    ASSERT_GE(v, -1024.0f);
    ASSERT_LE(v, 3071.0f);
  }
  for (float v : phantom.mr)
  {
    ASSERT_GE(v, 0.0f); // a magnitude image
  }
}

TEST(HeadPhantom, WithoutNoiseOrPartialVolumeEachVoxelIsItsCentresTissue)
{
  HeadPhantomParameters parameters = smallGrid();
  parameters.ctNoise = 0.0;
  parameters.mrNoise = 0.0;
  parameters.partialVolume = false;
  const HeadPhantom phantom = makeHeadPhantom(parameters);
  const GridShape& s = phantom.shape;
  for (int64_t k = 0; k < s.nz; ++k)
  {
    for (int64_t j = 0; j < s.ny; ++j)
    {
      for (int64_t i = 0; i < s.nx; ++i)
      {
        const int64_t v = s.index(i, j, k);
        const HeadTissue t = headTissueAt(-1.0 + 2.0 * i / double(s.nx - 1),
          -1.0 + 2.0 * j / double(s.ny - 1),
          -1.0 + 2.0 * k / double(s.nz - 1));
        ASSERT_EQ(phantom.label[v], uint8_t(t));
        ASSERT_EQ(phantom.ct[v], float(headTissueIntensity(t).ct));
        ASSERT_EQ(phantom.mr[v], float(headTissueIntensity(t).mr));
        ASSERT_EQ(phantom.labelFraction[v], 1.0f);
      }
    }
  }
  // Landmarks of the published geometry (normalized coordinates).
  EXPECT_EQ(headTissueAt(0, 0, 0), HeadTissue::GreyMatter);
  EXPECT_EQ(headTissueAt(0, 0.35, -0.25), HeadTissue::WhiteMatter);
  EXPECT_EQ(headTissueAt(-0.22, 0, -0.25), HeadTissue::Ventricles);
  EXPECT_EQ(headTissueAt(0, 0.1, -0.25), HeadTissue::Lesion);
  EXPECT_EQ(headTissueAt(0.68, 0, 0), HeadTissue::Bone);
  EXPECT_EQ(headTissueAt(0.71, 0, 0), HeadTissue::Scalp);
  EXPECT_EQ(headTissueAt(0.73, 0, 0), HeadTissue::Background);
  EXPECT_EQ(headTissueAt(0.07, 0.62, -0.5), HeadTissue::Sinus);
  EXPECT_EQ(headTissueAt(0, 0.42, -0.68), HeadTissue::Sinus);
  EXPECT_EQ(headTissueAt(0.22, 0.5, -0.66), HeadTissue::Fat);
}

TEST(HeadPhantom, PartialVolumeMixesOnlyAtBoundaries)
{
  HeadPhantomParameters parameters = smallGrid();
  parameters.ctNoise = 0.0;
  parameters.mrNoise = 0.0;
  const HeadPhantom phantom = makeHeadPhantom(parameters);
  int64_t mixed = 0;
  for (size_t v = 0; v < phantom.ct.size(); ++v)
  {
    const TissueIntensity pure = headTissueIntensity(static_cast<HeadTissue>(phantom.label[v]));
    if (phantom.labelFraction[v] == 1.0f)
    {
      ASSERT_EQ(phantom.ct[v], float(pure.ct));
      ASSERT_EQ(phantom.mr[v], float(pure.mr));
    }
    else
    {
      ++mixed;
      // The label holds the most supersamples: at least a ninth of 27 with 9 tissues.
      ASSERT_GE(phantom.labelFraction[v], 3.0f / 27.0f - 1e-6f);
      ASSERT_GE(phantom.ct[v], -1000.0f);
      ASSERT_LE(phantom.ct[v], 1100.0f);
    }
  }
  // Boundaries are a minority of the grid, but every shell has some.
  EXPECT_GT(mixed, 0);
  EXPECT_LT(mixed, int64_t(phantom.ct.size() / 5));
}

TEST(HeadPhantom, RefusesBadParameters)
{
  auto refuses = [](auto change)
  {
    HeadPhantomParameters p;
    change(p);
    EXPECT_THROW(checkHeadPhantomParameters(p), std::invalid_argument);
    EXPECT_THROW(makeHeadPhantom(p), std::invalid_argument);
  };
  refuses([](HeadPhantomParameters& p) { p.nx = 2; });
  refuses([](HeadPhantomParameters& p) { p.ny = 0; });
  refuses([](HeadPhantomParameters& p) { p.nz = -5; });
  refuses([](HeadPhantomParameters& p) { p.nx = kMaxHeadPhantomAxis + 1; });
  refuses([](HeadPhantomParameters& p) { p.nx = p.ny = p.nz = 1024; });
  refuses([](HeadPhantomParameters& p) { p.ctNoise = -1.0; });
  refuses([](HeadPhantomParameters& p) { p.ctNoise = std::nan(""); });
  refuses([](HeadPhantomParameters& p) { p.mrNoise = 2.0; });
  refuses([](HeadPhantomParameters& p) { p.supersamples = 0; });
  HeadPhantomParameters tiny;
  tiny.nx = tiny.ny = tiny.nz = 3;
  EXPECT_NO_THROW(makeHeadPhantom(tiny));
}

TEST(HeadPhantom, ReportsProgressOnTheCallingThread)
{
  HeadPhantomParameters parameters = smallGrid();
  std::vector<double> reported;
  const std::thread::id caller = std::this_thread::get_id();
  bool sameThread = true;
  std::vector<uint8_t> label(size_t(parameters.nx * parameters.ny * parameters.nz));
  HeadPhantomBuffers buffers;
  buffers.label = label.data();
  makeHeadPhantom(parameters,
    buffers,
    [&](double f)
    {
      reported.push_back(f);
      sameThread = sameThread && std::this_thread::get_id() == caller;
    });
  ASSERT_FALSE(reported.empty());
  EXPECT_TRUE(std::is_sorted(reported.begin(), reported.end()));
  EXPECT_EQ(reported.back(), 1.0);
  EXPECT_TRUE(sameThread);
}

// Issue 6: a box of the grid (one rank's piece, a downstream crop) is made directly, and
// each of its voxels is bit-identical to the same voxel of the whole phantom.
TEST(HeadPhantom, ABoxIsBitIdenticalToTheCropOfTheWholeGrid)
{
  HeadPhantomParameters p;
  p.nx = 23;
  p.ny = 17;
  p.nz = 11;
  p.partialVolume = true;
  const HeadPhantom whole = makeHeadPhantom(p);
  const std::vector<std::array<int64_t, 6>> boxes = { { 0, 22, 0, 16, 0, 10 },
    { 0, 0, 0, 0, 0, 0 }, { 22, 22, 16, 16, 10, 10 }, { 3, 19, 2, 9, 4, 7 },
    { 0, 22, 0, 16, 5, 5 }, { 11, 11, 0, 16, 0, 10 }, { 0, 22, 8, 16, 0, 10 } };
  for (const auto& e : boxes)
  {
    HeadPhantomBox box;
    std::copy(e.begin(), e.end(), box.extent);
    const auto n = static_cast<size_t>(box.voxelCount());
    std::vector<uint8_t> label(n);
    std::vector<float> ct(n), mr(n), fraction(n);
    makeHeadPhantom(p, box, HeadPhantomBuffers{ label.data(), ct.data(), mr.data(), fraction.data() });
    size_t local = 0;
    size_t mismatches = 0;
    for (int64_t k = e[4]; k <= e[5]; ++k)
    {
      for (int64_t j = e[2]; j <= e[3]; ++j)
      {
        for (int64_t i = e[0]; i <= e[1]; ++i, ++local)
        {
          const auto g = static_cast<size_t>(i + p.nx * (j + p.ny * k));
          mismatches += label[local] != whole.label[g] ||
            std::memcmp(&ct[local], &whole.ct[g], sizeof(float)) != 0 ||
            std::memcmp(&mr[local], &whole.mr[g], sizeof(float)) != 0 ||
            std::memcmp(&fraction[local], &whole.labelFraction[g], sizeof(float)) != 0;
        }
      }
    }
    EXPECT_EQ(local, n);
    EXPECT_EQ(mismatches, 0u) << "box " << e[0] << " " << e[1] << " " << e[2] << " " << e[3]
                              << " " << e[4] << " " << e[5];
  }
}

TEST(HeadPhantom, AnEmptyBoxWritesNothingAndABoxOutsideTheGridIsRefused)
{
  HeadPhantomParameters p;
  p.nx = 8;
  p.ny = 8;
  p.nz = 3;
  HeadPhantomBox empty; // 0 -1 0 -1 0 -1
  EXPECT_TRUE(empty.empty());
  EXPECT_EQ(empty.voxelCount(), 0);
  EXPECT_NO_THROW(makeHeadPhantom(p, empty, HeadPhantomBuffers{}));
  HeadPhantomBox outside;
  const int64_t e[6] = { 0, 7, 0, 7, 0, 3 };
  std::copy(e, e + 6, outside.extent);
  float value = 0.0f;
  EXPECT_THROW(
    makeHeadPhantom(p, outside, HeadPhantomBuffers{ nullptr, &value, nullptr, nullptr }),
    std::invalid_argument);
}

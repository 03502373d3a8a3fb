// SPDX-License-Identifier: BSD-3-Clause
// SPEC section 4: the entropy rate map (eq. 5.6), the erasure entropy map (eq. 5.16) and
// their globals. Hand cases are worked out in the comments; a brute-force oracle
// (HigherOrderReference.h) checks random volumes bit for bit.
#include "BlockHistogram.h"
#include "HigherOrderMeasures.h"
#include "HigherOrderReference.h"
#include "ParallelFor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace infofusion;

namespace
{

using reference::makeModel;
using reference::randomBins;

struct Maps
{
  std::vector<float> er, ee;
  HigherOrderGlobals globals;
  HigherOrderGlobals tableGlobals;
};

Maps run(const std::vector<uint16_t>& bins, int n, const GridShape& s)
{
  const QuantizedModel m = makeModel(bins, n);
  BlockHistogram h;
  h.build(m, s);
  Maps out;
  out.er.assign(bins.size(), -1.0f);
  out.ee.assign(bins.size(), -1.0f);
  computeHigherOrderMaps(m, s, h, out.er.data(), out.ee.data(), &out.globals);
  out.tableGlobals = computeHigherOrderGlobals(h);
  return out;
}

/// Smooth-ish random volume: a few blobs plus noise, so that keys repeat as in images.
std::vector<uint16_t> blobBins(const GridShape& s, int n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> noise(-1, 1);
  std::vector<uint16_t> bins(static_cast<size_t>(s.voxelCount()));
  for (int64_t z = 0; z < s.nz; ++z)
    for (int64_t y = 0; y < s.ny; ++y)
      for (int64_t x = 0; x < s.nx; ++x)
      {
        const double r = std::sqrt(double((x - s.nx / 2) * (x - s.nx / 2) +
          (y - s.ny / 3) * (y - s.ny / 3) + (z - s.nz / 2) * (z - s.nz / 2)));
        int b = static_cast<int>(r / 3.0) % n + noise(rng);
        b = std::min(n - 1, std::max(0, b));
        bins[s.index(x, y, z)] = (x + y) % 37 == 0 ? kInvalidBin : static_cast<uint16_t>(b);
      }
  return bins;
}

void expectNaN(float v, const std::string& what)
{
  EXPECT_TRUE(std::isnan(v)) << what << ": " << v;
}

const double kLog3 = std::log2(3.0);

} // namespace

TEST(HigherOrderMeasures, HandCaseSevenVoxels)
{
  // Bins 0 0 0 1 0 0 0 along x, N = 2 (tables in TestBlockHistogram): P3(0,0,0) = 4,
  // P3(0,0,1) = P3(1,0,0) = P3(0,1,0) = 2; P12(0,0) = 6, P12(1,0) = P12(0,1) = 2;
  // P13(0,0) = 6, P13(0,1) = P13(1,0) = 2; P23(0,0) = 6, P23(0,1) = P23(1,0) = 2. T = 10.
  // ER terms log2(P3/P12(x1,x2)): (0,0,0) 4/6 -> log2(2/3); (0,0,1) 2/6 -> -log2 3;
  // (1,0,0) 2/2 -> 0; (0,1,0) 2/2 -> 0.
  // Blocks ending at voxel a: (a-2, a-1, a) and (a+2, a+1, a).
  //   a=0: (0,0,0)                 -> ER = log2(3/2)
  //   a=1: (1,0,0)                 -> 0
  //   a=2: (0,0,0), (0,1,0)        -> log2(3/2) / 2
  //   a=3: (0,0,1), (0,0,1)        -> log2 3
  //   a=4: (0,1,0), (0,0,0)        -> log2(3/2) / 2
  //   a=5: (1,0,0)                 -> 0
  //   a=6: (0,0,0)                 -> log2(3/2)
  // EE terms log2(P3^3 / (P12 P13 P23)): (0,0,0) 64/216 -> 3 - 3 log2 3;
  // (0,0,1) 8/(6*2*2) -> -log2 3; (1,0,0) 8/(2*2*6) -> -log2 3; (0,1,0) 8/(2*6*2) -> -log2 3.
  // Blocks centred on a: (a-1, a, a+1): a=1 (0,0,0), a=2 (0,0,1), a=3 (0,1,0), a=4 (1,0,0),
  // a=5 (0,0,0); none at a = 0 and 6.
  const Maps m = run({ 0, 0, 0, 1, 0, 0, 0 }, 2, GridShape{ 7, 1, 1 });
  const double l32 = std::log2(1.5);
  const double er[7] = { l32, 0.0, l32 / 2, kLog3, l32 / 2, 0.0, l32 };
  for (int a = 0; a < 7; ++a)
  {
    EXPECT_FLOAT_EQ(m.er[a], static_cast<float>(er[a])) << a;
  }
  expectNaN(m.ee[0], "EE(0)");
  expectNaN(m.ee[6], "EE(6)");
  EXPECT_FLOAT_EQ(m.ee[1], static_cast<float>(3 * kLog3 - 3));
  EXPECT_FLOAT_EQ(m.ee[2], static_cast<float>(kLog3));
  EXPECT_FLOAT_EQ(m.ee[3], static_cast<float>(kLog3));
  EXPECT_FLOAT_EQ(m.ee[4], static_cast<float>(kLog3));
  EXPECT_FLOAT_EQ(m.ee[5], static_cast<float>(3 * kLog3 - 3));
  // H(X3|X1,X2) = -(1/10) [4 log2(2/3) + 2 (-log2 3)] = (4 log2(3/2) + 2 log2 3) / 10.
  // H^- = -(1/10) [4 (3 - 3 log2 3) + 3 * 2 (-log2 3)] = (18 log2 3 - 12) / 10.
  EXPECT_NEAR(m.globals.entropyRate, (4 * l32 + 2 * kLog3) / 10, 1e-12);
  EXPECT_NEAR(m.globals.erasureEntropy, (18 * kLog3 - 12) / 10, 1e-12);
  EXPECT_EQ(m.globals.blocks, 5u);
  EXPECT_EQ(m.tableGlobals.entropyRate, m.globals.entropyRate);
  EXPECT_EQ(m.tableGlobals.erasureEntropy, m.globals.erasureEntropy);
}

TEST(HigherOrderMeasures, HandCaseFiveVoxelsIsFullyPredictable)
{
  // Bins 0 1 1 0 1, N = 2: P3(0,1,1) = P3(1,1,0) = P3(1,0,1) = 2 and every pair count the
  // blocks use is 2, so each ER term is log2(2/2) = 0 and each EE term log2(8/8) = 0.
  //   a=0: (1,1,0); a=1: (0,1,1); a=2: (0,1,1), (1,0,1); a=3: (1,1,0); a=4: (1,0,1).
  //   EE: a=1 (0,1,1), a=2 (1,1,0), a=3 (1,0,1); none at 0 and 4.
  const Maps m = run({ 0, 1, 1, 0, 1 }, 2, GridShape{ 5, 1, 1 });
  for (int a = 0; a < 5; ++a)
  {
    EXPECT_EQ(m.er[a], 0.0f) << a;
    EXPECT_FALSE(std::signbit(m.er[a])) << "ER is +0, not -0, at " << a;
  }
  expectNaN(m.ee[0], "EE(0)");
  expectNaN(m.ee[4], "EE(4)");
  EXPECT_EQ(m.ee[1], 0.0f);
  EXPECT_EQ(m.ee[2], 0.0f);
  EXPECT_EQ(m.ee[3], 0.0f);
  EXPECT_EQ(m.globals.entropyRate, 0.0);
  EXPECT_EQ(m.globals.erasureEntropy, 0.0);
  EXPECT_EQ(m.globals.blocks, 3u);
}

TEST(HigherOrderMeasures, TwoDimensionalImage)
{
  // 3x3 image, N = 2 (tables in TestBlockHistogram):
  //   y=0: 0 0 1       P3: (0,0,1) 2, (1,0,0) 2, (0,1,1) 2, (1,1,0) 2, (1,1,1) 4; T = 12
  //   y=1: 0 1 1       P12: (0,0) 2, (1,0) 2, (0,1) 2, (1,1) 6
  //   y=2: 1 1 1       P13: (0,1) 4, (1,0) 4, (1,1) 4;  P23: (0,0) 2, (0,1) 2, (1,0) 2, (1,1) 6
  // ER terms: (0,0,1), (1,0,0), (0,1,1) -> 0; (1,1,0) 2/6 -> -log2 3; (1,1,1) 4/6 -> log2(2/3).
  // EE terms: (0,0,1) 8/(2*4*2) -> -1; (1,0,0) 8/(2*4*2) -> -1; (0,1,1) 8/(2*4*6) -> -log2 6;
  //   (1,1,0) -> -log2 6; (1,1,1) 64/(6*4*6) -> 2 - 2 log2 3.
  const std::vector<uint16_t> bins = { 0, 0, 1, 0, 1, 1, 1, 1, 1 };
  const GridShape s{ 3, 3, 1 };
  const Maps m = run(bins, 2, s);
  const double l32 = std::log2(1.5);
  // ER: (0,0): x (1,0,0), y (1,0,0) -> 0.  (1,0): y (1,1,0) -> log2 3.
  // (2,0): x (0,0,1), y (1,1,1) -> log2(3/2)/2.  (0,1): x (1,1,0) -> log2 3.
  // (1,1): no block ends there -> NaN.  (2,1): x (0,1,1) -> 0.
  // (0,2): x (1,1,1), y (0,0,1) -> log2(3/2)/2.  (1,2): y (0,1,1) -> 0.
  // (2,2): x (1,1,1), y (1,1,1) -> log2(3/2).
  EXPECT_EQ(m.er[s.index(0, 0, 0)], 0.0f);
  EXPECT_FLOAT_EQ(m.er[s.index(1, 0, 0)], static_cast<float>(kLog3));
  EXPECT_FLOAT_EQ(m.er[s.index(2, 0, 0)], static_cast<float>(l32 / 2));
  EXPECT_FLOAT_EQ(m.er[s.index(0, 1, 0)], static_cast<float>(kLog3));
  expectNaN(m.er[s.index(1, 1, 0)], "ER at the centre");
  EXPECT_EQ(m.er[s.index(2, 1, 0)], 0.0f);
  EXPECT_FLOAT_EQ(m.er[s.index(0, 2, 0)], static_cast<float>(l32 / 2));
  EXPECT_EQ(m.er[s.index(1, 2, 0)], 0.0f);
  EXPECT_FLOAT_EQ(m.er[s.index(2, 2, 0)], static_cast<float>(l32));
  // EE: corners have no centred block. (1,0): x (0,0,1) -> 1.  (0,1): y (0,0,1) -> 1.
  // (1,1): x (0,1,1), y (0,1,1) -> log2 6.  (2,1): y (1,1,1) and (1,2): x (1,1,1)
  // -> 2 log2 3 - 2.
  for (int64_t c : { s.index(0, 0, 0), s.index(2, 0, 0), s.index(0, 2, 0), s.index(2, 2, 0) })
  {
    expectNaN(m.ee[c], "EE at a corner");
  }
  EXPECT_FLOAT_EQ(m.ee[s.index(1, 0, 0)], 1.0f);
  EXPECT_FLOAT_EQ(m.ee[s.index(0, 1, 0)], 1.0f);
  EXPECT_FLOAT_EQ(m.ee[s.index(1, 1, 0)], static_cast<float>(std::log2(6.0)));
  EXPECT_FLOAT_EQ(m.ee[s.index(2, 1, 0)], static_cast<float>(2 * kLog3 - 2));
  EXPECT_FLOAT_EQ(m.ee[s.index(1, 2, 0)], static_cast<float>(2 * kLog3 - 2));
  // H = -(1/12) [2 (-log2 3) + 4 log2(2/3)] = (2 log2 3 + 4 log2(3/2)) / 12.
  EXPECT_NEAR(m.globals.entropyRate, (2 * kLog3 + 4 * l32) / 12, 1e-12);
  // H^- = -(1/12) [2 (-1) + 2 (-1) + 2 (-log2 6) + 2 (-log2 6) + 4 (2 - 2 log2 3)].
  EXPECT_NEAR(m.globals.erasureEntropy, (4 + 4 * std::log2(6.0) - 4 * (2 - 2 * kLog3)) / 12, 1e-12);
  const reference::HigherOrder ref = reference::computeHigherOrder(bins, s);
  EXPECT_TRUE(reference::sameBits(m.er, ref.er));
  EXPECT_TRUE(reference::sameBits(m.ee, ref.ee));
}

TEST(HigherOrderMeasures, LineAlongAnyAxisGivesTheSameMaps)
{
  const std::vector<uint16_t> bins = { 0, 0, 0, 1, 0, 0, 0 };
  const Maps mx = run(bins, 2, GridShape{ 7, 1, 1 });
  for (const GridShape& s : { GridShape{ 1, 7, 1 }, GridShape{ 1, 1, 7 } })
  {
    const Maps m = run(bins, 2, s);
    EXPECT_TRUE(reference::sameBits(m.er, mx.er));
    EXPECT_TRUE(reference::sameBits(m.ee, mx.ee));
    EXPECT_EQ(m.globals.entropyRate, mx.globals.entropyRate);
    EXPECT_EQ(m.globals.erasureEntropy, mx.globals.erasureEntropy);
  }
}

TEST(HigherOrderMeasures, NoBlockGivesNaN)
{
  const Maps m = run(std::vector<uint16_t>(8, 1), 2, GridShape{ 2, 2, 2 });
  for (size_t i = 0; i < 8; ++i)
  {
    expectNaN(m.er[i], "ER in 2x2x2");
    expectNaN(m.ee[i], "EE in 2x2x2");
  }
  EXPECT_EQ(m.globals.blocks, 0u);
  EXPECT_EQ(m.globals.entropyRate, 0.0);
  EXPECT_EQ(m.globals.erasureEntropy, 0.0);
  // 1x1 and 1x2 images too.
  const Maps one = run({ 1 }, 2, GridShape{ 1, 1, 1 });
  expectNaN(one.er[0], "ER 1x1");
  expectNaN(one.ee[0], "EE 1x1");
}

TEST(HigherOrderMeasures, InvalidVoxelsBreakBlocks)
{
  // 0 0 0 X 0 0 0: only (0,1,2) and (4,5,6) fit; P3(0,0,0) = P12(0,0) = P13(0,0) =
  // P23(0,0) = 4, so each term is log2(4/4) = 0 or log2(64/64) = 0.
  //   ER: a=0 (2,1,0) -> 0; a=1 none -> NaN; a=2 (0,1,2) -> 0; a=3 NaN; a=4 (6,5,4) -> 0;
  //   a=5 none -> NaN; a=6 (4,5,6) -> 0.
  //   EE: a=1 and a=5 -> 0; every other voxel NaN.
  const Maps m = run({ 0, 0, 0, kInvalidBin, 0, 0, 0 }, 2, GridShape{ 7, 1, 1 });
  EXPECT_EQ(m.er[0], 0.0f);
  expectNaN(m.er[1], "ER(1)");
  EXPECT_EQ(m.er[2], 0.0f);
  expectNaN(m.er[3], "ER at the invalid voxel");
  EXPECT_EQ(m.er[4], 0.0f);
  expectNaN(m.er[5], "ER(5)");
  EXPECT_EQ(m.er[6], 0.0f);
  for (int a : { 0, 2, 3, 4, 6 })
  {
    expectNaN(m.ee[a], "EE(" + std::to_string(a) + ")");
  }
  EXPECT_EQ(m.ee[1], 0.0f);
  EXPECT_EQ(m.ee[5], 0.0f);
  EXPECT_EQ(m.globals.blocks, 2u);
}

TEST(HigherOrderMeasures, MatchesBruteForceExactlyOnRandomVolume)
{
  const GridShape s{ 17, 13, 11 };
  const std::vector<uint16_t> bins = randomBins(s, 7, 0.05, 4321);
  const reference::HigherOrder ref = reference::computeHigherOrder(bins, s);
  for (int threads : { 1, 2, 3 })
  {
    setThreadCount(threads);
    const Maps m = run(bins, 7, s);
    EXPECT_TRUE(reference::sameBits(m.er, ref.er)) << threads;
    EXPECT_TRUE(reference::sameBits(m.ee, ref.ee)) << threads;
    for (size_t i = 0; i < bins.size(); ++i)
    {
      if (bins[i] == kInvalidBin)
      {
        ASSERT_TRUE(std::isnan(m.er[i]) && std::isnan(m.ee[i])) << i;
      }
    }
    // Globals against the map-free entropies: H(X1,X2,X3) - H(X1,X2) and
    // 3 H(X1,X2,X3) - H(X1,X2) - H(X1,X3) - H(X2,X3).
    EXPECT_NEAR(m.globals.entropyRate, ref.entropyRate, 1e-9);
    EXPECT_NEAR(m.globals.erasureEntropy, ref.erasureEntropy, 1e-9);
    EXPECT_EQ(m.globals.blocks, ref.blocks);
  }
  setThreadCount(0);
}

TEST(HigherOrderMeasures, ThreadBoxesMatchBruteForce)
{
  // Volumes big enough to be cut into boxes: along z, along y, and a 2D image along y.
  // The rings of y and z blocks restart at every box, so box edges must not show.
  const GridShape shapes[] = {
    GridShape{ 50, 40, 60 }, GridShape{ 60, 70, 30 }, GridShape{ 400, 300, 1 }
  };
  for (const GridShape& s : shapes)
  {
    const std::vector<uint16_t> bins = blobBins(s, 24, 5);
    const reference::HigherOrder ref = reference::computeHigherOrder(bins, s);
    for (int threads : { 1, 2, 3 })
    {
      setThreadCount(threads);
      const Maps m = run(bins, 24, s);
      EXPECT_TRUE(reference::sameBits(m.er, ref.er))
        << s.nx << "x" << s.ny << "x" << s.nz << " threads " << threads;
      EXPECT_TRUE(reference::sameBits(m.ee, ref.ee))
        << s.nx << "x" << s.ny << "x" << s.nz << " threads " << threads;
      EXPECT_NEAR(m.globals.entropyRate, ref.entropyRate, 1e-9);
      EXPECT_NEAR(m.globals.erasureEntropy, ref.erasureEntropy, 1e-9);
    }
  }
  setThreadCount(0);
}

namespace
{
/// A foreground ball (with scattered holes) in an invalid background, plus isolated valid
/// voxels in the background: most rows are all invalid or hold one span of valid voxels,
/// some hold several, as in a real head after the foreground mask.
std::vector<uint16_t> ballInInvalidBackground(const GridShape& s)
{
  std::mt19937 rng(7);
  std::vector<uint16_t> bins(s.voxelCount());
  for (int64_t z = 0; z < s.nz; ++z)
  {
    for (int64_t y = 0; y < s.ny; ++y)
    {
      for (int64_t x = 0; x < s.nx; ++x)
      {
        const double dx = (x - s.nx / 2.0) / (s.nx / 2.5);
        const double dy = (y - s.ny / 2.2) / (s.ny / 2.5);
        const double dz = (z - s.nz / 2.0) / (s.nz / 2.5);
        const double r = dx * dx + dy * dy + dz * dz;
        const auto b = static_cast<uint16_t>((int(r * 20) + int(rng() % 3)) % 12);
        bool valid = r < 1.0 && rng() % 23 != 0;
        valid = valid || rng() % 97 == 0;
        bins[s.index(x, y, z)] = valid ? b : kInvalidBin;
      }
    }
  }
  return bins;
}
} // namespace

// The count and map passes work only each row's spans of valid voxels, and the thread
// boxes are cut by valid voxels: both must leave the maps, bit for bit, and the block count
// as the brute force gives them, for any thread count and either outer axis.
TEST(HigherOrderMeasures, ValidSpansInAnInvalidBackgroundMatchBruteForce)
{
  const GridShape shapes[] = { GridShape{ 40, 30, 50 }, GridShape{ 45, 60, 20 },
    GridShape{ 7, 50, 40 }, GridShape{ 64, 33, 3 }, GridShape{ 5, 4, 70 },
    GridShape{ 300, 200, 1 } };
  for (const GridShape& s : shapes)
  {
    const std::vector<uint16_t> bins = ballInInvalidBackground(s);
    const reference::HigherOrder ref = reference::computeHigherOrder(bins, s);
    for (int threads : { 1, 2, 3 })
    {
      setThreadCount(threads);
      const QuantizedModel model = makeModel(bins, 12);
      BlockHistogram histogram;
      histogram.build(model, s);
      std::vector<float> er(bins.size(), -1.0f), ee(bins.size(), -1.0f);
      computeHigherOrderMaps(model, s, histogram, er.data(), ee.data(), nullptr);
      const std::string where = std::to_string(s.nx) + "x" + std::to_string(s.ny) + "x" +
        std::to_string(s.nz) + " threads " + std::to_string(threads);
      EXPECT_TRUE(reference::sameBits(er, ref.er)) << where;
      EXPECT_TRUE(reference::sameBits(ee, ref.ee)) << where;
      EXPECT_EQ(histogram.total(), ref.total) << where;
    }
  }
  setThreadCount(0);
}

TEST(HigherOrderMeasures, GlobalsAreTheBlockAveragesOfTheMaps)
{
  // Every ordered block ends at exactly one voxel and every block is centred on exactly
  // one, so sum_a |K_a| ER(a) = T H(X3|X1,X2) and sum_a |K_a| EE(a) = (T/2) H^-.
  const GridShape s{ 23, 19, 9 };
  const std::vector<uint16_t> bins = blobBins(s, 10, 3);
  const Maps m = run(bins, 10, s);
  const reference::HigherOrder ref = reference::computeHigherOrder(bins, s);
  const int64_t step[3] = { 1, s.nx, s.nx * s.ny };
  const int64_t dims[3] = { s.nx, s.ny, s.nz };
  auto fits = [&](int64_t x, int64_t y, int64_t z, int axis)
  {
    const int64_t c[3] = { x, y, z };
    for (int a = 0; a < 3; ++a)
    {
      if (c[a] < 0 || c[a] >= dims[a] || (a == axis && c[a] + 2 >= dims[a]))
      {
        return false;
      }
    }
    const int64_t i = s.index(x, y, z);
    return bins[i] != kInvalidBin && bins[i + step[axis]] != kInvalidBin &&
      bins[i + 2 * step[axis]] != kInvalidBin;
  };
  long double erSum = 0, eeSum = 0;
  for (int64_t z = 0; z < s.nz; ++z)
    for (int64_t y = 0; y < s.ny; ++y)
      for (int64_t x = 0; x < s.nx; ++x)
      {
        int erK = 0, eeK = 0;
        for (int axis = 0; axis < 3; ++axis)
        {
          const int64_t dx = axis == 0, dy = axis == 1, dz = axis == 2;
          erK += fits(x - 2 * dx, y - 2 * dy, z - 2 * dz, axis) + fits(x, y, z, axis);
          eeK += fits(x - dx, y - dy, z - dz, axis);
        }
        const int64_t i = s.index(x, y, z);
        ASSERT_EQ(erK == 0, std::isnan(m.er[i])) << i;
        ASSERT_EQ(eeK == 0, std::isnan(m.ee[i])) << i;
        if (erK > 0)
        {
          ASSERT_GE(m.er[i], 0.0f);
          erSum += erK * static_cast<long double>(m.er[i]);
        }
        if (eeK > 0)
        {
          ASSERT_GE(m.ee[i], 0.0f);
          eeSum += eeK * static_cast<long double>(m.ee[i]);
        }
      }
  const double t = static_cast<double>(ref.total);
  EXPECT_NEAR(static_cast<double>(erSum) / t, m.globals.entropyRate, 1e-5);
  EXPECT_NEAR(static_cast<double>(eeSum) / (t / 2), m.globals.erasureEntropy, 1e-5);
  EXPECT_NEAR(m.globals.entropyRate, ref.entropyRate, 1e-9);
  EXPECT_NEAR(m.globals.erasureEntropy, ref.erasureEntropy, 1e-9);
  EXPECT_GT(m.globals.entropyRate, 0.1);
}

TEST(HigherOrderMeasures, EitherMapMayBeNull)
{
  const GridShape s{ 17, 13, 11 };
  const std::vector<uint16_t> bins = randomBins(s, 5, 0.03, 11);
  const QuantizedModel model = makeModel(bins, 5);
  BlockHistogram h;
  h.build(model, s);
  std::vector<float> er(bins.size()), ee(bins.size()), er2(bins.size()), ee2(bins.size());
  HigherOrderGlobals g;
  computeHigherOrderMaps(model, s, h, er.data(), ee.data(), &g);
  computeHigherOrderMaps(model, s, h, er2.data(), nullptr, nullptr);
  computeHigherOrderMaps(model, s, h, nullptr, ee2.data(), nullptr);
  EXPECT_TRUE(reference::sameBits(er, er2));
  EXPECT_TRUE(reference::sameBits(ee, ee2));
  HigherOrderGlobals only;
  computeHigherOrderMaps(model, s, h, nullptr, nullptr, &only);
  EXPECT_EQ(only.entropyRate, g.entropyRate);
  EXPECT_EQ(only.erasureEntropy, g.erasureEntropy);
  EXPECT_EQ(only.blocks, g.blocks);
  EXPECT_GT(g.entropyRate, 0.0);
}

TEST(HigherOrderMeasures, RejectsMismatchedInput)
{
  const GridShape s{ 5, 1, 1 };
  const QuantizedModel model = makeModel({ 0, 1, 1, 0, 1 }, 2);
  std::vector<float> er(5), ee(5);
  BlockHistogram unbuilt;
  EXPECT_THROW(computeHigherOrderMaps(model, s, unbuilt, er.data(), ee.data(), nullptr),
    std::invalid_argument);
  EXPECT_EQ(computeHigherOrderGlobals(unbuilt).blocks, 0u);
  BlockHistogram h;
  h.build(model, s);
  try
  {
    computeHigherOrderMaps(model, GridShape{ 6, 1, 1 }, h, er.data(), ee.data(), nullptr);
    FAIL() << "size mismatch accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("5 voxels"), std::string::npos) << e.what();
  }
  // A histogram of another grid or bin count.
  EXPECT_THROW(
    computeHigherOrderMaps(model, GridShape{ 1, 5, 1 }, h, er.data(), ee.data(), nullptr),
    std::invalid_argument);
  const QuantizedModel other = makeModel({ 0, 1, 1, 0, 1 }, 3);
  EXPECT_THROW(
    computeHigherOrderMaps(other, s, h, er.data(), ee.data(), nullptr), std::invalid_argument);
  // A model whose blocks the histogram never saw.
  const QuantizedModel changed = makeModel({ 1, 1, 1, 1, 1 }, 2);
  EXPECT_THROW(
    computeHigherOrderMaps(changed, s, h, er.data(), ee.data(), nullptr), std::invalid_argument);
}

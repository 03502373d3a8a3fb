// SPDX-License-Identifier: BSD-3-Clause
// SPEC 11's background rule on the four cases it must meet, and its edge cases.
#include "Foreground.h"
#include "ParallelFor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace infofusion;

namespace
{
constexpr int64_t kN = 40;

struct Pair
{
  GridShape shape{ kN, kN, kN };
  std::vector<float> a, b;
  std::vector<uint8_t> truth; // 1 where the scene has tissue (or enclosed air)
};

double radius(int64_t x, int64_t y, int64_t z)
{
  const double c = (kN - 1) / 2.0;
  return std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
}

/// A head-like sphere of radius 14 (tissue) in background; `cavity` adds enclosed air of
/// radius 5 at the centre, with the background's values in both models.
template <typename Background, typename Tissue>
Pair makeScene(Background background, Tissue tissue, bool cavity)
{
  Pair p;
  const int64_t n = p.shape.voxelCount();
  p.a.resize(n);
  p.b.resize(n);
  p.truth.resize(n);
  std::mt19937_64 random(7);
  for (int64_t z = 0; z < kN; ++z)
    for (int64_t y = 0; y < kN; ++y)
      for (int64_t x = 0; x < kN; ++x)
      {
        const int64_t v = p.shape.index(x, y, z);
        const double r = radius(x, y, z);
        const bool inside = r <= 14.0;
        const bool air = !inside || (cavity && r <= 5.0);
        p.truth[v] = inside ? 1 : 0;
        if (air)
        {
          background(random, p.a[v], p.b[v]);
        }
        else
        {
          tissue(random, p.a[v], p.b[v]);
        }
      }
  return p;
}

/// The serial rule: the levels, the fill, then the rim (as vtkFusionForeground runs it).
std::vector<uint8_t> foregroundOf(const Pair& p, const uint8_t* overlap = nullptr,
  BackgroundLevel* levels = nullptr, bool rim = true)
{
  std::vector<uint8_t> low(p.a.size(), 1), fg(p.a.size()), anyLow(p.a.size(), 0);
  const BackgroundLevel la = markBackgroundLevel(p.a.data(), overlap, p.shape, low.data());
  const BackgroundLevel lb = markBackgroundLevel(p.b.data(), overlap, p.shape, low.data());
  if (levels)
  {
    levels[0] = la;
    levels[1] = lb;
  }
  markAtBackgroundLevel(p.a.data(), overlap, p.shape.voxelCount(), la, anyLow.data());
  markAtBackgroundLevel(p.b.data(), overlap, p.shape.voxelCount(), lb, anyLow.data());
  fillBackgroundFromBoundary(low.data(), p.shape, fg.data());
  if (rim)
  {
    removeThinRim(anyLow.data(), p.shape, fg.data());
  }
  return fg;
}

int64_t mismatches(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b)
{
  int64_t n = 0;
  for (size_t v = 0; v < a.size(); ++v)
  {
    n += a[v] != b[v];
  }
  return n;
}

void rician(std::mt19937_64& r, float& out, double signal, double sigma)
{
  std::normal_distribution<double> noise(0.0, sigma);
  const double re = signal + noise(r), im = noise(r);
  out = static_cast<float>(std::sqrt(re * re + im * im));
}

/// A voxel of a CT (A: `hounsfield` plus Gaussian noise of 6 HU) and an MR (B: Rician
/// magnitude of `signal` with sigma 0.02).
auto ctAndMr(double hounsfield, double signal)
{
  return [hounsfield, signal](std::mt19937_64& r, float& a, float& b)
  {
    a = static_cast<float>(hounsfield + std::normal_distribution<double>(0.0, 6.0)(r));
    rician(r, b, signal, 0.02);
  };
}

/// Air in both: CT -1000 HU, MR noise only.
const auto kCtMrAir = ctAndMr(-1000.0, 0.0);

/// A constant voxel in both models.
auto constant(float a, float b)
{
  return [a, b](std::mt19937_64&, float& va, float& vb)
  {
    va = a;
    vb = b;
  };
}

/// Every tissue voxel of the scene is foreground.
void expectTissueIsForeground(const std::vector<uint8_t>& fg, const Pair& p)
{
  for (size_t v = 0; v < fg.size(); ++v)
  {
    if (p.truth[v])
    {
      ASSERT_EQ(fg[v], 1) << "tissue voxel " << v << " taken for background";
    }
  }
}
} // namespace

TEST(Foreground, ZeroBackgroundOfSkullStrippedData)
{
  const Pair p = makeScene(
    constant(0.0f, 0.0f),
    [](std::mt19937_64& r, float& a, float& b)
    {
      a = static_cast<float>(50 + r() % 100);
      b = static_cast<float>(20 + r() % 200);
    },
    false);
  BackgroundLevel levels[2];
  const std::vector<uint8_t> fg = foregroundOf(p, nullptr, levels);
  EXPECT_TRUE(levels[0].found && levels[1].found);
  EXPECT_EQ(levels[0].level, 0.0);
  EXPECT_EQ(mismatches(fg, p.truth), 0);
}

TEST(Foreground, CtAirWithNoiseAndRicianMrNoise)
{
  const Pair p = makeScene(kCtMrAir, ctAndMr(40.0, 0.7), false);
  BackgroundLevel levels[2];
  const std::vector<uint8_t> fg = foregroundOf(p, nullptr, levels);
  ASSERT_TRUE(levels[0].found && levels[1].found);
  EXPECT_NEAR(levels[0].faceSpread, 6.0, 0.6);
  EXPECT_GT(levels[0].level, -1000.0 + 5 * 6.0);
  EXPECT_LT(levels[0].level, -900.0);
  // The Rician background's level lies between its noise and the tissue.
  EXPECT_GT(levels[1].level, 0.05);
  EXPECT_LT(levels[1].level, 0.3);
  // Background noise above the level makes isolated foreground specks at most.
  EXPECT_LE(mismatches(fg, p.truth), p.shape.voxelCount() / 1000);
  expectTissueIsForeground(fg, p);
}

TEST(Foreground, EnclosedAirCavityStaysForeground)
{
  const Pair p = makeScene(kCtMrAir, ctAndMr(1100.0, 0.6), true);
  const std::vector<uint8_t> fg = foregroundOf(p);
  const int64_t centre = p.shape.index(kN / 2, kN / 2, kN / 2);
  EXPECT_EQ(fg[centre], 1) << "the enclosed cavity must stay foreground";
  EXPECT_EQ(fg[0], 0);
  expectTissueIsForeground(fg, p);
}

TEST(Foreground, FacesThatAreTissueGiveNoBackground)
{
  // Noise everywhere, no dark border: the level is not below the middle of the range.
  Pair p;
  const int64_t n = p.shape.voxelCount();
  std::mt19937_64 r(3);
  for (int64_t v = 0; v < n; ++v)
  {
    p.a.push_back(static_cast<float>(r() % 1000));
    p.b.push_back(static_cast<float>(r() % 1000));
  }
  BackgroundLevel levels[2];
  const std::vector<uint8_t> fg = foregroundOf(p, nullptr, levels);
  EXPECT_FALSE(levels[0].found);
  EXPECT_EQ(mismatches(fg, std::vector<uint8_t>(n, 1)), 0);
}

TEST(Foreground, BothModelsMustBeAtTheBackgroundLevel)
{
  // A is zero outside the sphere, but B has tissue in a shell around it: the shell stays.
  Pair p = makeScene(constant(0.0f, 0.0f), constant(100.0f, 100.0f), false);
  std::vector<uint8_t> expected = p.truth;
  for (int64_t z = 0; z < kN; ++z)
    for (int64_t y = 0; y < kN; ++y)
      for (int64_t x = 0; x < kN; ++x)
      {
        const double rr = radius(x, y, z);
        if (rr > 14.0 && rr <= 16.0)
        {
          p.b[p.shape.index(x, y, z)] = 80.0f;
          expected[p.shape.index(x, y, z)] = 1;
        }
      }
  EXPECT_EQ(mismatches(foregroundOf(p), expected), 0);
}

TEST(Foreground, InvalidVoxelsArePassedThrough)
{
  // A ring of NaN in A (and outside B's overlap) around the sphere does not stop the fill.
  Pair p = makeScene(constant(0.0f, 0.0f), constant(100.0f, 100.0f), false);
  std::vector<uint8_t> overlap(p.a.size(), 1);
  for (int64_t v = 0; v < p.shape.voxelCount(); ++v)
  {
    const int64_t x = v % kN;
    if (x == 3)
    {
      p.a[v] = std::numeric_limits<float>::quiet_NaN();
    }
    if (x == 4)
    {
      overlap[v] = 0;
    }
  }
  EXPECT_EQ(mismatches(foregroundOf(p, overlap.data()), p.truth), 0);
}

TEST(Foreground, ATwoDimensionalImageFillsFromItsEdges)
{
  Pair p;
  p.shape = GridShape{ 30, 20, 1 };
  for (int64_t y = 0; y < 20; ++y)
    for (int64_t x = 0; x < 30; ++x)
    {
      const bool inside = x >= 5 && x < 25 && y >= 5 && y < 15;
      const bool hole = x >= 12 && x < 16 && y >= 8 && y < 12;
      p.a.push_back(inside && !hole ? 50.0f : 0.0f);
      p.b.push_back(inside && !hole ? 60.0f : 0.0f);
      p.truth.push_back(inside ? 1 : 0);
    }
  EXPECT_EQ(mismatches(foregroundOf(p), p.truth), 0);
}


TEST(Foreground, FaceMedianAndSpreadAreRobust)
{
  std::vector<double> faces = { 0, 0, 0, 0, 0, 0, 1000, 1000 }; // head touches a face
  const BackgroundLevel l = backgroundLevelFromFaces(faces, 0.0, 1000.0);
  EXPECT_TRUE(l.found);
  EXPECT_EQ(l.faceMedian, 0.0);
  EXPECT_EQ(l.level, 0.0);
  std::vector<double> none;
  EXPECT_FALSE(backgroundLevelFromFaces(none, 0.0, 1.0).found);
}

namespace
{
/// A real CT's geometry: -2048 padding outside a circular field of view (radius 18 in x
/// and y, every z), air of -1000 HU with noise inside it, the head sphere of soft tissue
/// and an enclosed air cavity; the MR is Rician everywhere (its own field of view).
Pair makePaddedCtScene()
{
  Pair p = makeScene(kCtMrAir, ctAndMr(40.0, 0.7), true);
  const double c = (kN - 1) / 2.0;
  for (int64_t z = 0; z < kN; ++z)
    for (int64_t y = 0; y < kN; ++y)
      for (int64_t x = 0; x < kN; ++x)
      {
        if (std::hypot(x - c, y - c) > 18.0)
        {
          p.a[p.shape.index(x, y, z)] = -2048.0f;
        }
      }
  return p;
}
} // namespace

TEST(Foreground, CtPaddingOutsideTheFieldOfViewAndTheAirInsideAreBackground)
{
  const Pair p = makePaddedCtScene();
  BackgroundLevel levels[2];
  const std::vector<uint8_t> fg = foregroundOf(p, nullptr, levels);
  ASSERT_TRUE(levels[0].found);
  EXPECT_TRUE(levels[0].padding);
  EXPECT_EQ(levels[0].paddingValue, -2048.0);
  // The level comes from the air inside the field of view, not from the padding.
  EXPECT_GT(levels[0].level, -1000.0 + 5 * 6.0);
  EXPECT_LT(levels[0].level, -900.0);
  EXPECT_FALSE(levels[1].padding);
  const int64_t centre = p.shape.index(kN / 2, kN / 2, kN / 2);
  EXPECT_EQ(fg[centre], 1) << "the enclosed cavity must stay foreground";
  EXPECT_LE(mismatches(fg, p.truth), p.shape.voxelCount() / 1000);
  expectTissueIsForeground(fg, p);
}

TEST(Foreground, PaddingRuleLeavesAZeroBackgroundWhenTissueTouchesTheFaces)
{
  // Skull-stripped data whose brain is cut by the grid: a quarter of the faces or more at
  // zero, and tissue on the rest. The tissue's broad spread is not background noise.
  Pair p;
  p.shape = GridShape{ kN, kN, kN };
  const int64_t n = p.shape.voxelCount();
  std::mt19937_64 r(5);
  for (int64_t v = 0; v < n; ++v)
  {
    const int64_t x = v % kN;
    const bool tissue = x >= kN / 2 + 4; // 40 % of the grid, touching five faces
    p.a.push_back(tissue ? static_cast<float>(50 + r() % 200) : 0.0f);
    p.b.push_back(tissue ? static_cast<float>(20 + r() % 300) : 0.0f);
    p.truth.push_back(tissue ? 1 : 0);
  }
  BackgroundLevel levels[2];
  const std::vector<uint8_t> fg = foregroundOf(p, nullptr, levels);
  ASSERT_TRUE(levels[0].found && levels[1].found);
  EXPECT_FALSE(levels[0].padding);
  EXPECT_EQ(levels[0].level, 0.0);
  EXPECT_EQ(mismatches(fg, p.truth), 0);
}

TEST(Foreground, PaddingNeedsAQuarterOfTheFacesAtTheMinimum)
{
  // A tenth of the faces at -3024 and the rest air: the first rule, which sees the air.
  std::vector<double> faces;
  for (int i = 0; i < 100; ++i)
  {
    faces.push_back(i < 10 ? -3024.0 : -1000.0 + (i % 7));
  }
  BackgroundLevel l = backgroundLevelFromFaces(faces, -3024.0, 3071.0);
  EXPECT_TRUE(l.found);
  EXPECT_FALSE(l.padding);
  EXPECT_LT(l.level, -950.0);
  // Two thirds at -3024: the padding rule, with the same air.
  faces.clear();
  for (int i = 0; i < 99; ++i)
  {
    faces.push_back(i % 3 ? -3024.0 : -1000.0 + (i % 7));
  }
  l = backgroundLevelFromFaces(faces, -3024.0, 3071.0);
  EXPECT_TRUE(l.found);
  EXPECT_TRUE(l.padding);
  EXPECT_GT(l.level, -1000.0);
  EXPECT_LT(l.level, -950.0);
}

namespace
{
/// The padded CT scene with what a real scanner adds around the head: a table slab of 3
/// voxels (y 33 to 35) that the CT shows (200 HU) and the MR does not (its air noise); a
/// shell of one voxel around the head where the CT has air and the coarser MR still
/// shows tissue; and an ear, a sheet 2 voxels thick (x 19 to 20) out of the head to
/// y = 2, that both models show.
Pair makeScannerScene()
{
  Pair p = makePaddedCtScene();
  std::mt19937_64 r(11);
  const auto air = kCtMrAir;
  for (int64_t z = 0; z < kN; ++z)
    for (int64_t y = 0; y < kN; ++y)
      for (int64_t x = 0; x < kN; ++x)
      {
        const int64_t v = p.shape.index(x, y, z);
        const double rr = radius(x, y, z);
        const bool ear = x >= 19 && x <= 20 && y >= 2 && y < kN / 2 && rr > 14.0 && z >= 17 && z <= 22;
        if (p.a[v] == -2048.0f)
        {
          continue;
        }
        if (ear)
        {
          ctAndMr(40.0, 0.7)(r, p.a[v], p.b[v]);
          p.truth[v] = 1;
        }
        else if (y >= 33 && y <= 35 && rr > 14.0)
        {
          float unused = 0.0f;
          air(r, unused, p.b[v]);
          p.a[v] = 200.0f;
        }
        else if (rr > 14.0 && rr <= 15.0)
        {
          float unused = 0.0f;
          ctAndMr(0.0, 0.6)(r, unused, p.b[v]);
        }
      }
  return p;
}
} // namespace

TEST(Foreground, RimPeelsTheTableAndTheAirShellButNotTheEarOrTheCavity)
{
  const Pair p = makeScannerScene();
  const std::vector<uint8_t> without = foregroundOf(p, nullptr, nullptr, false);
  const std::vector<uint8_t> fg = foregroundOf(p);
  int64_t table = 0, tableLeft = 0, shell = 0, shellLeft = 0;
  for (int64_t z = 0; z < kN; ++z)
    for (int64_t y = 0; y < kN; ++y)
      for (int64_t x = 0; x < kN; ++x)
      {
        const int64_t v = p.shape.index(x, y, z);
        const double rr = radius(x, y, z);
        if (p.a[v] == 200.0f)
        {
          table += without[v];
          // What may be left of the table is where it touches the head (the peel reaches
          // that part from below only).
          tableLeft += fg[v] && rr > 14.0 + kRimDepth + 0.5;
        }
        else if (rr > 14.0 && rr <= 15.0 && !p.truth[v] && p.a[v] != -2048.0f)
        {
          shell += without[v];
          shellLeft += fg[v];
        }
      }
  // The fill alone keeps them (the other model is above its level), the rim does not.
  EXPECT_GT(table, 1000);
  EXPECT_GT(shell, 1000);
  // A table voxel whose MR noise happens to be above the MR's level is read as tissue
  // by both models and stays (a speck, 1 of the table's 2480 here).
  EXPECT_LE(tableLeft, table / 500);
  EXPECT_LE(shellLeft, shell / 100);
  expectTissueIsForeground(fg, p); // the head, the ear
  EXPECT_EQ(fg[p.shape.index(kN / 2, kN / 2, kN / 2)], 1) << "the enclosed cavity";
}

TEST(Foreground, SameForAnyThreadCount)
{
  // The fill and the level (the cavity scene), and the padding and the rim (the scanner's).
  for (const Pair& p : { makeScene(kCtMrAir, ctAndMr(40.0, 0.7), true), makeScannerScene() })
  {
    setThreadCount(1);
    const std::vector<uint8_t> one = foregroundOf(p);
    setThreadCount(3);
    const std::vector<uint8_t> three = foregroundOf(p);
    setThreadCount(0);
    EXPECT_EQ(mismatches(one, three), 0);
  }
}

TEST(Foreground, RimIgnoresPaddingAndInvalidVoxels)
{
  // B is a resampled MR: exactly 0 (its fill) beyond x = 10, where A's tissue goes on to
  // the grid's edge. Neither the fill nor a NaN is a reading of the background, so the
  // tissue there keeps its surface.
  Pair p = makeScene(kCtMrAir, ctAndMr(40.0, 0.7), false);
  for (int64_t v = 0; v < p.shape.voxelCount(); ++v)
  {
    const int64_t x = v % kN;
    if (x > 10)
    {
      p.b[v] = 0.0f;
    }
    if (x == 5)
    {
      p.b[v] = std::numeric_limits<float>::quiet_NaN();
    }
  }
  BackgroundLevel levels[2];
  const std::vector<uint8_t> fg = foregroundOf(p, nullptr, levels);
  ASSERT_TRUE(levels[1].padding);
  expectTissueIsForeground(fg, p);
}

TEST(Foreground, SlabsHandOverWindingBackgroundForAnyThreadCount)
{
  // A 72 x 64 x 64 grid (large enough for one slab per thread) of tissue walls at every
  // 8th z, each with one hole, alternately at x low and x high: the background winds from
  // slab to slab and back. Checked against a plain breadth-first fill.
  Pair p;
  p.shape = GridShape{ 72, 64, 64 };
  const int64_t n = p.shape.voxelCount();
  p.a.assign(n, 0.0f);
  p.b.assign(n, 0.0f);
  for (int64_t z = 4; z < 64; z += 8)
    for (int64_t y = 1; y < 63; ++y)
      for (int64_t x = 1; x < 71; ++x)
      {
        const bool hole = ((z / 8) % 2 == 0) ? (x < 4 && y < 4) : (x > 67 && y > 59);
        if (!hole)
        {
          p.a[p.shape.index(x, y, z)] = 100.0f;
          p.b[p.shape.index(x, y, z)] = 100.0f;
        }
      }
  // A closed box of tissue: its inside stays foreground.
  for (int64_t z = 20; z < 28; ++z)
    for (int64_t y = 20; y < 40; ++y)
      for (int64_t x = 20; x < 40; ++x)
      {
        const bool wall = z == 20 || z == 27 || y == 20 || y == 39 || x == 20 || x == 39;
        p.a[p.shape.index(x, y, z)] = wall ? 100.0f : 0.0f;
        p.b[p.shape.index(x, y, z)] = wall ? 100.0f : 0.0f;
      }
  std::vector<uint8_t> low(n, 1);
  markBackgroundLevel(p.a.data(), nullptr, p.shape, low.data());
  markBackgroundLevel(p.b.data(), nullptr, p.shape, low.data());
  // The reference: a breadth-first fill from every boundary voxel.
  std::vector<uint8_t> reference(n, 1);
  std::vector<int64_t> queue;
  for (int64_t z = 0; z < 64; ++z)
    for (int64_t y = 0; y < 64; ++y)
      for (int64_t x = 0; x < 72; ++x)
      {
        const bool boundary = x == 0 || x == 71 || y == 0 || y == 63 || z == 0 || z == 63;
        const int64_t v = p.shape.index(x, y, z);
        if (boundary && low[v])
        {
          reference[v] = 0;
          queue.push_back(v);
        }
      }
  for (size_t head = 0; head < queue.size(); ++head)
  {
    const int64_t v = queue[head];
    const int64_t x = v % 72, y = (v / 72) % 64, z = v / (72 * 64);
    const int64_t next[6][4] = { { x - 1, y, z, v - 1 }, { x + 1, y, z, v + 1 },
      { x, y - 1, z, v - 72 }, { x, y + 1, z, v + 72 }, { x, y, z - 1, v - 72 * 64 },
      { x, y, z + 1, v + 72 * 64 } };
    for (const auto& q : next)
    {
      if (q[0] >= 0 && q[0] < 72 && q[1] >= 0 && q[1] < 64 && q[2] >= 0 && q[2] < 64 &&
        low[q[3]] && reference[q[3]])
      {
        reference[q[3]] = 0;
        queue.push_back(q[3]);
      }
    }
  }
  EXPECT_EQ(reference[p.shape.index(30, 30, 24)], 1); // inside the closed box
  EXPECT_EQ(reference[p.shape.index(30, 30, 2)], 0);
  for (int threads : { 1, 2, 3, 7 })
  {
    setThreadCount(threads);
    std::vector<uint8_t> fg(n);
    const int64_t count = fillBackgroundFromBoundary(low.data(), p.shape, fg.data());
    EXPECT_EQ(mismatches(fg, reference), 0) << threads << " threads";
    EXPECT_EQ(count, static_cast<int64_t>(std::count(reference.begin(), reference.end(), 1)));
  }
  setThreadCount(0);
}

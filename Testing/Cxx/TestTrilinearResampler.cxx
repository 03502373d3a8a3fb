// SPDX-License-Identifier: BSD-3-Clause
// SPEC section 1: B resampled onto A's grid, trilinear, NaN and no overlap outside.
#include "ParallelFor.h"
#include "TrilinearResampler.h"

#include "RandomSamples.h"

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

GridGeometry grid(int64_t nx,
  int64_t ny,
  int64_t nz,
  double sx = 1,
  double sy = 1,
  double sz = 1,
  double ox = 0,
  double oy = 0,
  double oz = 0)
{
  GridGeometry g;
  g.shape.nx = nx;
  g.shape.ny = ny;
  g.shape.nz = nz;
  g.spacing[0] = sx;
  g.spacing[1] = sy;
  g.spacing[2] = sz;
  g.origin[0] = ox;
  g.origin[1] = oy;
  g.origin[2] = oz;
  return g;
}

std::vector<float> randomValues(int64_t n, unsigned seed)
{
  return randomSamples(
    static_cast<size_t>(n), seed, std::uniform_real_distribution<float>(-50.0f, 50.0f));
}

/// `g` with the given direction (row-major 3 x 3).
GridGeometry withDirection(GridGeometry g, const double (&direction)[9])
{
  std::memcpy(g.direction, direction, sizeof direction);
  return g;
}

/// Random values (seeded) on grid s, and their resampling onto grid t.
struct RandomResampling
{
  GridGeometry s, t;
  std::vector<float> src;
  ResampleResult r;
};

RandomResampling resampleRandom(const GridGeometry& s, const GridGeometry& t, unsigned seed)
{
  RandomResampling x{ s, t, randomValues(s.shape.voxelCount(), seed), {} };
  resampleTrilinear(x.src.data(), x.s, x.t, x.r);
  return x;
}

/// Target voxel v lies outside the source grid: no overlap, and NaN.
void expectOutside(const ResampleResult& r, size_t v)
{
  EXPECT_EQ(r.overlap[v], 0) << v;
  EXPECT_TRUE(std::isnan(r.values[v])) << v;
}
} // namespace

TEST(TrilinearResampler, IdentityGridReproducesValuesExactly)
{
  const GridGeometry g = grid(5, 4, 3, 0.9375, 1.1, 2.5, 10.0, -5.0, 3.25);
  std::vector<float> src = randomValues(g.shape.voxelCount(), 1);
  src[7] = kNaNf; // stays at its own voxel only
  ResampleResult r;
  resampleTrilinear(src.data(), g, g, r);
  ASSERT_EQ(r.values.size(), src.size());
  EXPECT_EQ(r.overlapCount, 60);
  for (size_t v = 0; v < src.size(); ++v)
  {
    EXPECT_EQ(r.overlap[v], 1);
    if (v == 7)
    {
      EXPECT_TRUE(std::isnan(r.values[v]));
    }
    else
    {
      EXPECT_EQ(r.values[v], src[v]) << v;
    }
  }
  // Same for an oblique direction (a rotation about z by 30 degrees).
  const double c = std::cos(std::acos(-1.0) / 6), s = std::sin(std::acos(-1.0) / 6);
  const double rot[9] = { c, -s, 0, s, c, 0, 0, 0, 1 };
  const GridGeometry o = withDirection(g, rot);
  resampleTrilinear(src.data(), o, o, r);
  EXPECT_EQ(r.overlapCount, 60);
  for (size_t v = 0; v < src.size(); ++v)
  {
    if (v != 7)
    {
      EXPECT_EQ(r.values[v], src[v]) << v;
    }
  }
}

TEST(TrilinearResampler, HalfVoxelShiftGivesTheAverage)
{
  // Source 4x3x2, spacing 2; target shifted by half a voxel (1 mm) along x, 3 wide.
  auto [s, t, src, r] =
    resampleRandom(grid(4, 3, 2, 2, 2, 2), grid(3, 3, 2, 2, 2, 2, 1.0, 0, 0), 2);
  EXPECT_EQ(r.overlapCount, 18);
  for (int64_t z = 0; z < 2; ++z)
  {
    for (int64_t y = 0; y < 3; ++y)
    {
      for (int64_t x = 0; x < 3; ++x)
      {
        const double expected =
          0.5 * src[s.shape.index(x, y, z)] + 0.5 * src[s.shape.index(x + 1, y, z)];
        EXPECT_FLOAT_EQ(r.values[t.shape.index(x, y, z)], static_cast<float>(expected));
      }
    }
  }
  // Half a voxel along every axis: the mean of the 8 corners.
  const GridGeometry t3 = grid(3, 2, 1, 2, 2, 2, 1.0, 1.0, 1.0);
  resampleTrilinear(src.data(), s, t3, r);
  EXPECT_EQ(r.overlapCount, 6);
  for (int64_t y = 0; y < 2; ++y)
  {
    for (int64_t x = 0; x < 3; ++x)
    {
      double sum = 0;
      for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx)
            sum += src[s.shape.index(x + dx, y + dy, dz)];
      EXPECT_NEAR(r.values[t3.shape.index(x, y, 0)], sum / 8, 1e-4);
    }
  }
  // A quarter voxel: weights 3/4 and 1/4.
  const GridGeometry tq = grid(3, 1, 1, 2, 2, 2, 0.5, 0, 0);
  resampleTrilinear(src.data(), s, tq, r);
  for (int64_t x = 0; x < 3; ++x)
  {
    EXPECT_NEAR(r.values[x], 0.75 * src[x] + 0.25 * src[x + 1], 1e-5);
  }
}

TEST(TrilinearResampler, NonOverlappingGridsGiveZeroOverlap)
{
  const auto [s, t, src, r] = resampleRandom(grid(4, 4, 4), grid(4, 4, 4, 1, 1, 1, 100, 0, 0), 3);
  EXPECT_EQ(r.overlapCount, 0);
  for (size_t v = 0; v < 64; ++v)
  {
    expectOutside(r, v);
  }
}

TEST(TrilinearResampler, PartialOverlapAndUpperEdge)
{
  // Target shifted by one voxel along +x: its last column falls outside.
  auto [s, t, src, r] = resampleRandom(grid(4, 2, 2), grid(4, 2, 2, 1, 1, 1, 1, 0, 0), 4);
  EXPECT_EQ(r.overlapCount, 12);
  for (int64_t z = 0; z < 2; ++z)
    for (int64_t y = 0; y < 2; ++y)
      for (int64_t x = 0; x < 4; ++x)
      {
        const int64_t v = t.shape.index(x, y, z);
        if (x < 3)
        {
          EXPECT_EQ(r.overlap[v], 1);
          EXPECT_EQ(r.values[v], src[s.shape.index(x + 1, y, z)]); // x = 2 is the upper edge
        }
        else
        {
          expectOutside(r, v);
        }
      }
  // Within 1e-6 voxels of the edge counts as inside; beyond it does not.
  const GridGeometry in = grid(1, 1, 1, 1, 1, 1, 3.0 + 5e-7, 0, 0);
  resampleTrilinear(src.data(), s, in, r);
  EXPECT_EQ(r.overlapCount, 1);
  EXPECT_EQ(r.values[0], src[3]);
  const GridGeometry out = grid(1, 1, 1, 1, 1, 1, 3.0 + 1e-5, 0, 0);
  resampleTrilinear(src.data(), s, out, r);
  EXPECT_EQ(r.overlapCount, 0);
}

TEST(TrilinearResampler, SizeOneDimensionNeedsIndexZero)
{
  // A 3x3x1 slice: a target at z = 0 overlaps, at z = 0.5 it does not.
  const GridGeometry slice = grid(3, 3, 1, 1, 1, 4);
  auto [s, t, src, r] = resampleRandom(slice, slice, 5);
  EXPECT_EQ(r.overlapCount, 9);
  EXPECT_EQ(r.values[4], src[4]);
  const GridGeometry off = grid(3, 3, 1, 1, 1, 4, 0, 0, 2.0);
  resampleTrilinear(src.data(), s, off, r);
  EXPECT_EQ(r.overlapCount, 0);
  // Half a voxel in x inside the slice still interpolates in x.
  const GridGeometry half = grid(2, 1, 1, 1, 1, 4, 0.5, 0, 0);
  resampleTrilinear(src.data(), s, half, r);
  EXPECT_EQ(r.overlapCount, 2);
  EXPECT_FLOAT_EQ(r.values[0], 0.5f * src[0] + 0.5f * src[1]);
}

TEST(TrilinearResampler, NonFiniteNeighbourGivesNaN)
{
  const GridGeometry s = grid(4, 1, 1);
  const std::vector<float> src = { 1, kNaNf, 3, 5 };
  const GridGeometry t = grid(3, 1, 1, 1, 1, 1, 0.5, 0, 0);
  ResampleResult r;
  resampleTrilinear(src.data(), s, t, r);
  EXPECT_EQ(r.overlapCount, 3); // NaN values, but the points overlap
  EXPECT_TRUE(std::isnan(r.values[0]));
  EXPECT_TRUE(std::isnan(r.values[1]));
  EXPECT_FLOAT_EQ(r.values[2], 4.0f);
  // Infinity too.
  const std::vector<double> inf = { 1, 2, std::numeric_limits<double>::infinity(), 5 };
  resampleTrilinear(inf.data(), s, t, r);
  EXPECT_FLOAT_EQ(r.values[0], 1.5f);
  EXPECT_TRUE(std::isnan(r.values[1]));
  EXPECT_TRUE(std::isnan(r.values[2]));
}

TEST(TrilinearResampler, MirroredDirectionMapsCorrectly)
{
  // Source stored with x mirrored: direction diag(-1, 1, 1), origin at the far end, so
  // source index i sits at physical x = 3 - i. Target index x sits at physical x.
  const double mirrorX[9] = { -1, 0, 0, 0, 1, 0, 0, 0, 1 };
  auto [s, t, src, r] =
    resampleRandom(withDirection(grid(4, 2, 1, 1, 1, 1, 3.0, 0, 0), mirrorX), grid(4, 2, 1), 6);
  EXPECT_EQ(r.overlapCount, 8);
  for (int64_t y = 0; y < 2; ++y)
    for (int64_t x = 0; x < 4; ++x)
    {
      EXPECT_EQ(r.values[t.shape.index(x, y, 0)], src[s.shape.index(3 - x, y, 0)]);
    }
  // Mirrored with spacing 2 and a half-voxel shift: target x = 1 mm lies between source
  // indices (6 - 1)/2 = 2.5, i.e. the mean of source 2 and 3.
  const GridGeometry s2 = withDirection(grid(4, 1, 1, 2, 1, 1, 6.0, 0, 0), mirrorX);
  const GridGeometry t2 = grid(1, 1, 1, 1, 1, 1, 1.0, 0, 0);
  const std::vector<float> line = { 10, 20, 30, 40 };
  resampleTrilinear(line.data(), s2, t2, r);
  EXPECT_FLOAT_EQ(r.values[0], 35.0f);
}

TEST(TrilinearResampler, RotatedDirectionMapsCorrectly)
{
  // Source direction rotates +90 degrees about z: index (i, j) sits at physical (-j, i).
  // Target (axis-aligned, 3 x 4, origin (-2, 0)): (x, y) at physical (x - 2, y), so it
  // reads source (i, j) = (y, 2 - x).
  const double rot[9] = { 0, -1, 0, 1, 0, 0, 0, 0, 1 };
  const auto [s, t, src, r] =
    resampleRandom(withDirection(grid(4, 3, 1), rot), grid(3, 4, 1, 1, 1, 1, -2.0, 0, 0), 7);
  EXPECT_EQ(r.overlapCount, 12);
  for (int64_t y = 0; y < 4; ++y)
    for (int64_t x = 0; x < 3; ++x)
    {
      EXPECT_EQ(r.values[t.shape.index(x, y, 0)], src[s.shape.index(y, 2 - x, 0)]);
    }
}

TEST(TrilinearResampler, IntegerSourceAndErrors)
{
  const GridGeometry s = grid(2, 1, 1);
  const std::vector<unsigned char> src = { 10, 250 };
  const GridGeometry t = grid(1, 1, 1, 1, 1, 1, 0.5, 0, 0);
  ResampleResult r;
  resampleTrilinear(src.data(), s, t, r);
  EXPECT_FLOAT_EQ(r.values[0], 130.0f);
  GridGeometry empty = grid(0, 1, 1);
  EXPECT_THROW(resampleTrilinear(src.data(), empty, t, r), std::invalid_argument);
  EXPECT_THROW(resampleTrilinear(src.data(), s, empty, r), std::invalid_argument);
  GridGeometry singular = s;
  singular.direction[0] = 0.0; // first row all zero
  EXPECT_THROW(resampleTrilinear(src.data(), singular, t, r), std::invalid_argument);
  GridGeometry zeroSpacing = s;
  zeroSpacing.spacing[1] = 0.0;
  EXPECT_THROW(resampleTrilinear(src.data(), zeroSpacing, t, r), std::invalid_argument);
}

TEST(TrilinearResampler, ThreadCountDoesNotChangeTheResult)
{
  const double c = std::cos(0.3), sn = std::sin(0.3);
  const double rot[9] = { c, 0, sn, 0, 1, 0, -sn, 0, c };
  const GridGeometry s = withDirection(grid(40, 30, 20, 1.1, 0.9, 1.3, -3, 2, 1), rot);
  const GridGeometry t = grid(50, 35, 25, 0.8, 0.8, 0.8, -4, 1, 0);
  std::vector<float> src = randomValues(s.shape.voxelCount(), 8);
  src[1234] = kNaNf;
  ResampleResult one, many;
  setThreadCount(1);
  resampleTrilinear(src.data(), s, t, one);
  setThreadCount(2);
  resampleTrilinear(src.data(), s, t, many);
  setThreadCount(0);
  EXPECT_GT(one.overlapCount, 0);
  EXPECT_LT(one.overlapCount, t.shape.voxelCount());
  EXPECT_EQ(one.overlapCount, many.overlapCount);
  EXPECT_EQ(one.overlap, many.overlap);
  EXPECT_EQ(
    std::memcmp(one.values.data(), many.values.data(), one.values.size() * sizeof(float)), 0);
}

TEST(GridGeometry, SameGrid)
{
  const GridGeometry g = grid(4, 5, 6, 0.5, 0.5, 2.0, 1, 2, 3);
  EXPECT_TRUE(g.sameGrid(g));
  GridGeometry h = g;
  h.origin[0] += 1e-9;
  EXPECT_TRUE(g.sameGrid(h));
  h.origin[0] += 1e-3;
  EXPECT_FALSE(g.sameGrid(h));
  h = g;
  h.shape.nz = 7;
  EXPECT_FALSE(g.sameGrid(h));
  h = g;
  h.spacing[2] = 2.001;
  EXPECT_FALSE(g.sameGrid(h));
  h = g;
  h.direction[0] = -1;
  EXPECT_FALSE(g.sameGrid(h));
}

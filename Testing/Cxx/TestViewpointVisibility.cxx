// SPDX-License-Identifier: BSD-3-Clause
// SPEC 13's viewpoint-class channel and the opacity fit (Rendering/Core/ViewpointVisibility.h).
#include "ParallelFor.h"
#include "ViewpointVisibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <stdexcept>

using namespace infofusion;
using namespace infofusion::render;

namespace
{
/// A 32^3 volume: class 1 a ball of radius `inner` at the centre, class 2 the shell out to
/// radius `outer`, empty outside.
ClassVolume nestedBalls(double inner, double outer)
{
  ClassVolume v;
  v.shape = GridShape{ 32, 32, 32 };
  v.classes = 2;
  v.label.resize(static_cast<size_t>(v.shape.voxelCount()));
  for (int64_t z = 0; z < 32; ++z)
    for (int64_t y = 0; y < 32; ++y)
      for (int64_t x = 0; x < 32; ++x)
      {
        const double r = std::sqrt((x - 15.5) * (x - 15.5) + (y - 15.5) * (y - 15.5) + (z - 15.5) * (z - 15.5));
        v.label[static_cast<size_t>(v.shape.index(x, y, z))] = r <= inner ? 1 : r <= outer ? 2 : 0;
      }
  return v;
}
} // namespace

TEST(ViewpointVisibility, TwelveUnitViewpointsInOppositePairs)
{
  const auto views = icosahedronViewpoints();
  ASSERT_EQ(views.size(), 12u);
  for (const auto& v : views)
  {
    EXPECT_NEAR(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], 1.0, 1e-12);
    int opposite = 0;
    for (const auto& w : views)
    {
      opposite += std::fabs(v[0] + w[0]) + std::fabs(v[1] + w[1]) + std::fabs(v[2] + w[2]) < 1e-12;
    }
    EXPECT_EQ(opposite, 1);
  }
}

TEST(ViewpointVisibility, AnOpaqueShellHidesWhatItEncloses)
{
  const ClassVolume v = nestedBalls(6.0, 12.0);
  const ChannelVisibility hidden = classVisibility(v, { 0.5, 1.0 }, icosahedronViewpoints());
  EXPECT_EQ(hidden.p[0], 0.0);
  EXPECT_DOUBLE_EQ(hidden.p[1], 1.0);
  // A transparent shell shows the core, which then takes more than its volume's share
  // per sample seen (nothing in front of it).
  const ChannelVisibility open = classVisibility(v, { 0.5, 0.01 }, icosahedronViewpoints());
  EXPECT_GT(open.p[0], 0.5);
  EXPECT_NEAR(open.p[0] + open.p[1], 1.0, 1e-12);
  ASSERT_EQ(open.visibility.size(), 24u);
  for (double x : open.visibility)
  {
    EXPECT_GT(x, 0.0);
  }
}

TEST(ViewpointVisibility, SameChannelForAnyThreadCount)
{
  const ClassVolume v = nestedBalls(5.0, 13.0);
  setThreadCount(1);
  const ChannelVisibility one = classVisibility(v, { 0.3, 0.07 }, icosahedronViewpoints());
  setThreadCount(3);
  const ChannelVisibility three = classVisibility(v, { 0.3, 0.07 }, icosahedronViewpoints());
  setThreadCount(0);
  EXPECT_EQ(one.visibility, three.visibility); // bit for bit
  EXPECT_EQ(one.p, three.p);
}

TEST(ViewpointVisibility, TheFitReachesAUniformTarget)
{
  const ClassVolume v = nestedBalls(6.0, 13.0);
  const OpacityFit fit = fitClassOpacities(v, { 1.0, 1.0 }, icosahedronViewpoints());
  EXPECT_LT(fit.kl, 0.01) << "p " << fit.p[0] << " " << fit.p[1];
  EXPECT_NEAR(fit.p[0], 0.5, 0.06);
  // The shell in front must be the more transparent for the core to be seen as much.
  EXPECT_LT(fit.opacity[1], fit.opacity[0]);
  for (double a : fit.opacity)
  {
    EXPECT_GE(a, kMinimumClassOpacity);
    EXPECT_LE(a, kMaximumClassOpacity);
  }
  EXPECT_DOUBLE_EQ(klDivergenceBits(fit.p, fit.q), fit.kl);
  EXPECT_GE(fit.iterations, 1);
}

TEST(ViewpointVisibility, KlDivergenceInBits)
{
  EXPECT_DOUBLE_EQ(klDivergenceBits({ 0.5, 0.5 }, { 0.5, 0.5 }), 0.0);
  EXPECT_DOUBLE_EQ(klDivergenceBits({ 1.0, 0.0 }, { 0.5, 0.5 }), 1.0);
  EXPECT_TRUE(std::isinf(klDivergenceBits({ 0.5, 0.5 }, { 1.0, 0.0 })));
}

TEST(ViewpointVisibility, BadInputsAreRefused)
{
  ClassVolume v = nestedBalls(6.0, 12.0);
  const auto views = icosahedronViewpoints();
  EXPECT_THROW(classVisibility(v, { 0.5 }, views), std::invalid_argument);
  EXPECT_THROW(classVisibility(v, { 0.5, 1.5 }, views), std::invalid_argument);
  EXPECT_THROW(fitClassOpacities(v, { 0.0, 0.0 }, views), std::invalid_argument);
  v.label[0] = 3;
  EXPECT_THROW(classVisibility(v, { 0.5, 0.5 }, views), std::invalid_argument);
  v.label.pop_back();
  EXPECT_THROW(classVisibility(v, { 0.5, 0.5 }, views), std::invalid_argument);
}
